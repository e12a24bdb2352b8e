#include "semiactive/run/run_files.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "semiactive/metrics/simulation_log.hpp"

namespace semiactive::run {

nlohmann::json run_configuration_json(const sim::Scenario& s, const std::string& controller) {
  nlohmann::json settings = nlohmann::json::object();
  if (s.document) {
    if (const toml::table* c = (*s.document)["controllers"][controller].as_table()) {
      std::ostringstream text;
      text << toml::json_formatter{*c};
      settings = nlohmann::json::parse(text.str());
    }
  }
  return {{"scenario", s.name},
          {"scenario_file", s.file.string()},
          {"vehicle", s.vehicle.name},
          {"vehicle_file", s.vehicle_file.string()},
          {"speed_mps", s.speed_mps},
          {"duration_s", s.duration_s},
          {"ts", s.ts},
          {"plant_step", s.plant.step},
          {"log", s.log_rate == sim::LogRate::plant ? "plant" : "control"},
          {"damper", s.damper == sim::DamperKind::ideal ? "ideal" : "er"},
          {"measurements", std::string(model::to_string(s.sensors.set))},
          {"estimation", s.estimation == sim::Estimation::true_state ? "true-state" : "observer"},
          {"acceleration_noise", s.sensors.acceleration_noise},
          {"position_noise", s.sensors.position_noise},
          {"sensor_seed", s.sensors.seed},
          {"controller", controller},
          {"controller_settings", settings}};
}

nlohmann::json run_summary_json(const sim::Scenario& scenario, const std::string& controller,
                                const RunRecord& record) {
  return {{"configuration", run_configuration_json(scenario, controller)},
          {"metrics", record.metrics.to_json()},
          {"wall_time_s", record.wall_time_s}};
}

RunFiles save_run(const sim::Scenario& scenario, const std::string& controller, const RunRecord& record,
                  const std::filesystem::path& dir) {
  files::make_output_folder(dir, "output folder");
  const RunFiles files{dir / (controller + ".csv"), dir / (controller + ".json")};
  (scenario.log_rate == sim::LogRate::plant ? record.log.plant : record.log.control).write_csv(files.csv);
  files::write_file_atomically(files.json, run_summary_json(scenario, controller, record).dump(2));
  return files;
}

std::vector<std::string> non_finite_fields(const nlohmann::json& j, const std::string& path) {
  std::vector<std::string> found;
  if (j.is_null() || (j.is_number_float() && !std::isfinite(j.get<double>()))) {
    found.push_back(path.empty() ? "(root)" : path);
  } else if (j.is_object()) {
    for (const auto& [key, value] : j.items()) {
      for (std::string& f : non_finite_fields(value, path.empty() ? key : path + "." + key))
        found.push_back(std::move(f));
    }
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) {
      for (std::string& f : non_finite_fields(j[i], path + "[" + std::to_string(i) + "]"))
        found.push_back(std::move(f));
    }
  }
  return found;
}

void require_finite_results(const nlohmann::json& j, const std::string& what) {
  const std::vector<std::string> bad = non_finite_fields(j);
  if (bad.empty()) return;
  std::string list;
  for (std::size_t i = 0; i < bad.size() && i < 8; ++i) list += (i ? ", " : "") + bad[i];
  if (bad.size() > 8) list += ", ... (" + std::to_string(bad.size()) + " in all)";
  throw std::runtime_error(what + ": results are not finite (NaN or Inf): " + list);
}

}  // namespace semiactive::run
