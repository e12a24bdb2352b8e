/// Scenarios, closed-loop runs, the controllers.
#include <memory>
#include <mutex>
#include <stdexcept>
#include <type_traits>
#include <variant>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "bindings.hpp"
#include "semiactive/catalogue/controller_factory.hpp"
#include "semiactive/io/toml_table.hpp"
#include "semiactive/io/vehicle_file.hpp"
#include "semiactive/metrics/closed_loop_metrics.hpp"
#include "semiactive/model/discretisation.hpp"
#include "semiactive/optimal/optimal_mpc.hpp"
#include "semiactive/run/closed_loop_run.hpp"
#include "semiactive/sim/closed_loop.hpp"
#include "semiactive/sim/scenario.hpp"
#include "semiactive/sweep/run_scenario.hpp"
#include "semiactive/sweep/sweep_task.hpp"

namespace py = pybind11;

namespace semiactive::python {

namespace {

/// A Python value as a TOML value (bool before int: a Python bool is an int).
std::unique_ptr<toml::node> toml_value(const py::handle& value, const std::string& key) {
  if (py::isinstance<py::bool_>(value)) return std::make_unique<toml::value<bool>>(value.cast<bool>());
  if (py::isinstance<py::int_>(value))
    return std::make_unique<toml::value<std::int64_t>>(value.cast<std::int64_t>());
  if (py::isinstance<py::float_>(value)) return std::make_unique<toml::value<double>>(value.cast<double>());
  if (py::isinstance<py::str>(value))
    return std::make_unique<toml::value<std::string>>(value.cast<std::string>());
  if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    auto array = std::make_unique<toml::array>();
    for (const py::handle item : value) {
      std::unique_ptr<toml::node> element = toml_value(item, key);
      element->visit([&](auto& v) { array->push_back(v); });
    }
    return array;
  }
  // numpy scalars and anything else that converts to a float.
  if (py::hasattr(value, "__float__") && !py::isinstance<py::str>(value))
    return std::make_unique<toml::value<double>>(value.cast<double>());
  throw std::invalid_argument(key + ": a value must be a bool, int, float, str or a list of them, got " +
                              std::string(py::str(value.get_type().attr("__name__"))));
}

/// A log as {column: float64 array}.
py::dict log_columns(const metrics::SimulationLog& log) {
  py::dict out;
  const std::size_t rows = log.rows();
  const std::size_t n = log.columns().size();
  for (std::size_t c = 0; c < n; ++c) {
    py::array_t<double> column(static_cast<py::ssize_t>(rows));
    double* data = column.mutable_data();
    for (std::size_t r = 0; r < rows; ++r) data[r] = log.at(r, c);
    out[py::str(log.columns()[c])] = column;
  }
  return out;
}

/// A law's settings keys with their defaults ({key: default}; None for a key the law only tests for):
/// what the factory's reader asks of an empty settings table, so the list is the reader's own. The defaults
/// are those of `car` (the MPC presets scale with the car); `discrete` is its model at the control period.
py::dict controller_settings(const std::string& name, const model::FullCarModel& car,
                             const model::DiscreteModel& discrete) {
  const toml::table empty;
  io::TomlTable table(empty, "controllers()", "controllers." + name);
  // The speed is read only by a look-ahead preview, which a default never asks for.
  const realtime_catalogue::ControllerContext context{&car, &discrete, 20.0, 0.0, 0.0};
  {
    const std::unique_lock<std::mutex> lock = run::lock_if_not_reentrant(name);
    try {
      (void)catalogue::make_controller(name, context, &table);
    } catch (const std::runtime_error&) {
      // Built without IPOPT, optimal-mpc reads its settings and then cannot be made: its keys are known.
      if (name != "optimal-mpc" || optimal::optimal_mpc_available()) throw;
    } catch (const std::invalid_argument&) {
      // replay cannot be made without its file, which it has asked for by then.
      if (name != "replay") throw;
    }
  }
  py::dict out;
  for (const io::TomlTable::AskedKey& key : table.asked()) {
    out[py::str(key.key)] = std::visit(
        [](const auto& v) -> py::object {
          if constexpr (std::is_same_v<std::decay_t<decltype(v)>, std::monostate>)
            return py::none();
          else
            return py::cast(v);
        },
        key.fallback);
  }
  return out;
}

}  // namespace

std::vector<sim::ScenarioOverride> overrides_from(const py::dict& values, const std::string& prefix) {
  std::vector<sim::ScenarioOverride> overrides;
  for (const auto& [k, v] : values) {
    const std::string key = prefix + py::str(k).cast<std::string>();
    overrides.emplace_back(key, *toml_value(v, key));
  }
  return overrides;
}

void register_simulation(py::module_& m) {
  py::class_<sim::Scenario>(m, "Scenario", "A scenario file read and checked (load_scenario)")
      .def_readonly("name", &sim::Scenario::name)
      .def_readonly("description", &sim::Scenario::description)
      .def_readonly("file", &sim::Scenario::file)
      .def_readonly("vehicle_file", &sim::Scenario::vehicle_file)
      .def_readwrite("vehicle", &sim::Scenario::vehicle, "the car (a changed Vehicle may be set)")
      .def_readonly("speed_mps", &sim::Scenario::speed_mps)
      .def_readonly("duration_s", &sim::Scenario::duration_s)
      .def_readonly("ts", &sim::Scenario::ts, "control period [s]")
      .def_property_readonly("plant_step", [](const sim::Scenario& s) { return s.plant.step; })
      .def_property_readonly(
          "log",
          [](const sim::Scenario& s) { return s.log_rate == sim::LogRate::plant ? "plant" : "control"; })
      .def("steps", &sim::Scenario::steps)
      .def("__copy__", [](const sim::Scenario& s) { return s; })
      .def("__repr__", [](const sim::Scenario& s) { return "<semiactive.Scenario '" + s.name + "'>"; });

  m.def(
      "load_scenario",
      [](const std::filesystem::path& path, const py::dict& overrides) {
        return sweep::load_run_scenario(path, overrides_from(overrides));
      },
      py::arg("path"), py::arg("overrides") = py::dict(),
      "Reads a scenario file with {dotted key: value} changes applied to it first (checked as if written "
      "in the file): {'sensors.seed': 3, 'road.0.seed': 7, 'controllers.lpv-mpc.horizon': 20}, and keys "
      "of its vehicle file under 'vehicle.': {'vehicle.body.sprung_mass': 1500.0} (the keys of a sweep)");

  m.def(
      "_simulate",
      [](const sim::Scenario& scenario, const std::string& controller, const py::dict& settings) {
        sim::Scenario run = scenario;
        if (!settings.empty()) {
          // The settings as keys of the scenario's [controllers.<name>] table, read by the law itself.
          toml::table document = scenario.document ? *scenario.document : toml::table{};
          sim::apply_overrides(document, overrides_from(settings, "controllers." + controller + "."),
                               scenario.file.string());
          run.document = std::make_shared<const toml::table>(std::move(document));
        }
        std::optional<metrics::ClosedLoopLog> log;
        nlohmann::json metrics;
        {
          const py::gil_scoped_release release;
          run::RunRecord record = run::run_scenario(run, controller);
          metrics = record.metrics.to_json();
          log.emplace(std::move(record.log));
        }
        py::dict out;
        out["metrics"] = json_text(metrics);
        out["control"] = log_columns(log->control);
        out["plant"] = log_columns(log->plant);
        out["ts"] = log->ts;
        out["plant_step"] = log->plant_step;
        return out;
      },
      py::arg("scenario"), py::arg("controller"), py::arg("settings") = py::dict());

  m.def(
      "_controllers",
      [](const std::optional<model::VehicleParameters>& vehicle, double ts) {
        const model::FullCarModel car(
            vehicle ? *vehicle : io::load_vehicle(io::data_directory() / "vehicles" / "sedan.toml"));
        const model::DiscreteModel discrete = model::discretise(car, ts);
        py::dict out;
        for (const realtime_catalogue::ControllerInfo& c : catalogue::controller_catalogue()) {
          py::dict law;
          law["description"] = c.description;
          law["settings"] = controller_settings(c.name, car, discrete);
          out[py::str(c.name)] = law;
        }
        return out;
      },
      py::arg("vehicle"), py::arg("ts"));
  m.def("log_columns", &sim::log_columns, "The columns of a closed-loop log, in order");
}

}  // namespace semiactive::python
