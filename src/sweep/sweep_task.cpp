#include "semiactive/sweep/sweep_task.hpp"

#include <chrono>
#include <mutex>

#include "semiactive/model/discretisation.hpp"
#include "semiactive/road/road_segment.hpp"
#include "semiactive/run/closed_loop_run.hpp"
#include "semiactive/sim/observer_estimator.hpp"
#include "semiactive/sim/scenario.hpp"
#include "semiactive/sweep/run_scenario.hpp"

namespace semiactive::sweep {

std::string check_sweep_run(const SweepRun& run) {
  const sim::Scenario scenario = load_run_scenario(run.scenario_file, run.overrides);
  const model::FullCarModel car(scenario.vehicle);
  const model::DiscreteModel discrete = model::discretise(car, scenario.ts, scenario.sensors.set);
  (void)road::make_road_profile(scenario.road);
  (void)sim::make_state_estimator(scenario, car);
  const std::unique_lock<std::mutex> lock = run::lock_if_not_reentrant(run.controller);
  (void)sim::make_scenario_controller(scenario, run.controller, car, discrete);
  return scenario.name;
}

SweepResult run_sweep_task(const SweepRun& run) {
  SweepResult result;
  result.index = run.index;
  const auto start = std::chrono::steady_clock::now();
  try {
    const sim::Scenario scenario = load_run_scenario(run.scenario_file, run.overrides);
    result.scenario_name = scenario.name;
    result.metrics = run::run_scenario(scenario, run.controller).metrics.to_json();
  } catch (const std::exception& e) {
    result.error = e.what();
    result.metrics = nullptr;
  }
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

std::vector<std::string> metric_keys() {
  std::vector<std::string> keys;
  const nlohmann::json defaults = metrics::ClosedLoopMetrics{}.to_json();
  for (const auto& item : defaults.items()) keys.push_back(item.key());
  return keys;
}

}  // namespace semiactive::sweep
