#include "run_support.hpp"

#include <chrono>
#include <iostream>
#include <map>
#include <sstream>

#include "semiactive/sim/observer_estimator.hpp"

namespace semiactive::apps {

nlohmann::json scenario_json(const sim::Scenario& s, const std::string& controller) {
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

RunOutput run_and_save(const sim::Scenario& scenario, const std::string& controller,
                       const std::filesystem::path& out, bool show_progress, sim::RunOptions options) {
  if (!options.estimator) options.estimator = estimator_factory();
  const auto start = std::chrono::steady_clock::now();
  if (show_progress) {
    options.progress = [&](double fraction) {
      std::cerr << "\r  " << scenario.name << " / " << controller << ": "
                << static_cast<int>(fraction * 100.0) << " %" << std::flush;
    };
  }
  const sim::ClosedLoopLog log = sim::run_closed_loop(scenario, controller, options);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (show_progress) std::cerr << "  (" << seconds << " s)\n";
  RunOutput r;
  r.metrics = metrics::closed_loop_metrics(log, scenario.vehicle);
  r.csv = out / (controller + ".csv");
  r.json = out / (controller + ".json");
  write_log(scenario, log, r.csv);
  const nlohmann::json summary = {{"configuration", scenario_json(scenario, controller)},
                                  {"metrics", r.metrics.to_json()},
                                  {"wall_time_s", seconds}};
  sim::write_file_atomically(r.json, summary.dump(2));
  return r;
}

void write_log(const sim::Scenario& scenario, const sim::ClosedLoopLog& log,
               const std::filesystem::path& csv) {
  (scenario.log_rate == sim::LogRate::plant ? log.plant : log.control).write_csv(csv);
}

sim::EstimatorFactory estimator_factory() {
  // One observer design per scenario, shared by every controller run on it.
  auto cache = std::make_shared<std::map<std::string, observer::ObserverGain>>();
  return [cache](const sim::Scenario& s,
                 const model::FullCarModel& car) -> std::unique_ptr<sim::StateEstimator> {
    if (s.estimation == sim::Estimation::true_state) return std::make_unique<sim::TrueStateEstimator>();
    if (s.observer == sim::ObserverKind::kalman)
      return sim::make_state_estimator(s, car);  // no design to share
    const std::string key = s.file.string() + "|" + s.name;
    auto it = cache->find(key);
    if (it == cache->end()) it = cache->emplace(key, sim::scenario_observer_gain(s, car)).first;
    return std::make_unique<sim::ObserverEstimator>(car, it->second);
  };
}

}  // namespace semiactive::apps
