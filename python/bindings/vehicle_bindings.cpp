/// Vehicle parameters and the linear full-car model.
#include <optional>

#include <pybind11/eigen.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "bindings.hpp"
#include "semiactive/io/vehicle_file.hpp"
#include "semiactive/model/discretisation.hpp"
#include "semiactive/model/model_matrices.hpp"

namespace py = pybind11;

namespace semiactive::python {

void register_vehicle(py::module_& m) {
  using model::AxleParameters;
  using model::DamperParameters;
  using model::VehicleParameters;
  py::class_<AxleParameters>(m, "AxleParameters", "One axle's suspension and wheel (SI units)")
      .def(py::init<>())
      .def_readwrite("unsprung_mass", &AxleParameters::unsprung_mass, "mus [kg], per wheel")
      .def_readwrite("spring_stiffness", &AxleParameters::spring_stiffness, "k [N/m], per corner")
      .def_readwrite("nominal_damping", &AxleParameters::nominal_damping, "c_nom [N s/m], per corner")
      .def_readwrite("tyre_stiffness", &AxleParameters::tyre_stiffness, "kt [N/m], per wheel");
  py::class_<DamperParameters>(m, "DamperParameters", "Semi-active damper range and dynamics")
      .def(py::init<>())
      .def_readwrite("c_min", &DamperParameters::c_min, "smallest damping [N s/m]")
      .def_readwrite("c_max", &DamperParameters::c_max, "largest damping [N s/m]")
      .def_readwrite("time_constant", &DamperParameters::time_constant, "lag of the damping [s]")
      .def_readwrite("travel_limit", &DamperParameters::travel_limit, "admissible deflection +/- [m]");
  py::class_<VehicleParameters>(m, "Vehicle", "Parameters of the 7-DOF full-car model (SI units)")
      .def_static("load", &io::load_vehicle, py::arg("path"), "Reads and checks a vehicle file (TOML)")
      .def_readwrite("name", &VehicleParameters::name)
      .def_readwrite("source", &VehicleParameters::source)
      .def_readwrite("sprung_mass", &VehicleParameters::sprung_mass, "ms [kg]")
      .def_readwrite("roll_inertia", &VehicleParameters::roll_inertia, "Ix [kg m^2]")
      .def_readwrite("pitch_inertia", &VehicleParameters::pitch_inertia, "Iy [kg m^2]")
      .def_readwrite("lf", &VehicleParameters::lf, "CoG to front axle [m]")
      .def_readwrite("lr", &VehicleParameters::lr, "CoG to rear axle [m]")
      .def_readwrite("tf", &VehicleParameters::tf, "front half track [m]")
      .def_readwrite("tr", &VehicleParameters::tr, "rear half track [m]")
      .def_readwrite("front", &VehicleParameters::front)
      .def_readwrite("rear", &VehicleParameters::rear)
      .def_readwrite("damper", &VehicleParameters::damper)
      .def(
          "validate", [](const VehicleParameters& p) { model::validate(p, p.name); },
          "Raises ValueError naming the field when a value is not physical")
      .def("__copy__", [](const VehicleParameters& p) { return p; })
      .def("__deepcopy__", [](const VehicleParameters& p, py::dict) { return p; });

  m.def(
      "_model",
      [](const VehicleParameters& parameters, std::optional<double> ts, const std::string& measurements) {
        model::validate(parameters, parameters.name);
        const model::FullCarModel car(parameters);
        const model::MeasurementSet set = model::parse_measurement_set(measurements);
        const double period = ts.value_or(model::kDefaultSamplingPeriod);
        const model::DiscreteModel discrete = model::discretise(car, period, set);
        py::dict out;
        out["vehicle"] = parameters.name;
        out["ts"] = period;
        out["measurements"] = std::string(model::to_string(set));
        out["state_names"] = model::FullCarModel::state_names();
        out["road_names"] = model::FullCarModel::road_names();
        out["input_names"] = model::FullCarModel::input_names();
        out["output_names"] = discrete.measurements.names;
        for (const model::NamedMatrix& matrix : model::model_matrices(car, discrete))
          out[py::str(std::string(matrix.name))] = matrix.value;
        return out;
      },
      py::arg("vehicle"), py::arg("ts") = py::none(), py::arg("measurements") = "slides");
}

}  // namespace semiactive::python
