/// The offline observer design (LMIs by CSDP, or Riccati).
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "semiactive/observer_design/gain_file.hpp"
#include "semiactive/observer_design/observer_design.hpp"

namespace py = pybind11;

namespace semiactive::python {

void register_observer(py::module_& m) {
  m.def(
      "_design_observer",
      [](const model::VehicleParameters& vehicle, double ts, const std::string& measurements,
         const py::dict& settings) {
        observer::DesignSettings s;
        for (const auto& [k, v] : settings) {
          const std::string key = py::str(k);
          if (key == "lambda")
            s.lambda = v.cast<double>();
          else if (key == "mu")
            s.mu = v.cast<double>();
          else if (key == "radius")
            s.radius = v.cast<double>();
          else if (key == "noise_accel")
            s.noise_accel = v.cast<double>();
          else if (key == "noise_position")
            s.noise_position = v.cast<double>();
          else if (key == "method")
            s.method = observer::parse_design_method(v.cast<std::string>());
          else if (key == "damping")
            s.damping = observer::parse_damping_design(v.cast<std::string>());
          else if (key == "schedule")
            s.schedule = observer::parse_schedule_kind(v.cast<std::string>());
          else if (key == "interior_samples")
            s.interior_samples = v.cast<int>();
          else
            throw std::invalid_argument("design_observer: " + key +
                                        ": unknown setting (lambda, mu, radius, noise_accel, noise_position, "
                                        "method, damping, schedule, interior_samples)");
        }
        s.validate();
        model::validate(vehicle, vehicle.name);
        const model::FullCarModel car(vehicle);
        const model::MeasurementSet set = model::parse_measurement_set(measurements);
        const py::gil_scoped_release release;
        return json_text(observer_design::gain_to_json(observer_design::design_observer(car, ts, set, s)));
      },
      py::arg("vehicle"), py::arg("ts"), py::arg("measurements"), py::arg("settings"));
}

}  // namespace semiactive::python
