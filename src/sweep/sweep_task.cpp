#include "semiactive/sweep/sweep_task.hpp"

#include <chrono>
#include <mutex>

#include "semiactive/control/controller_factory.hpp"
#include "semiactive/metrics/closed_loop_metrics.hpp"
#include "semiactive/model/discretisation.hpp"
#include "semiactive/road/road_segment.hpp"
#include "semiactive/sim/closed_loop.hpp"
#include "semiactive/sim/observer_estimator.hpp"
#include "semiactive/sim/scenario.hpp"
#include "semiactive/sweep/run_scenario.hpp"

namespace semiactive::sweep {

std::unique_lock<std::mutex> lock_if_not_reentrant(const std::string& controller) {
  static std::mutex ipopt;
  if (controller == "optimal-mpc") return std::unique_lock<std::mutex>(ipopt);
  return {};
}

namespace {

/// The one place the sweep calls the simulator and the metrics.
metrics::ClosedLoopMetrics simulate(const sim::Scenario& scenario, const std::string& controller) {
  const std::unique_lock<std::mutex> lock = lock_if_not_reentrant(controller);
  return metrics::closed_loop_metrics(sim::run_closed_loop(scenario, controller), scenario.vehicle);
}

}  // namespace

std::string check_sweep_run(const SweepRun& run) {
  const sim::Scenario scenario = load_run_scenario(run.scenario_file, run.overrides);
  const model::FullCarModel car(scenario.vehicle);
  const model::DiscreteModel discrete = model::discretise(car, scenario.ts, scenario.sensors.set);
  (void)road::make_road_profile(scenario.road);
  (void)sim::make_state_estimator(scenario, car);
  // As run_closed_loop builds it: a law that previews the road checks the speed and the sensor's reach.
  const control::ControllerContext context{&car, &discrete, scenario.speed_mps, scenario.preview.distance_m,
                                           scenario.preview.delay_s};
  std::optional<io::TomlTable> settings = scenario.controller_settings(run.controller);
  const std::unique_lock<std::mutex> lock = lock_if_not_reentrant(run.controller);
  (void)control::make_controller(run.controller, context, settings ? &*settings : nullptr);
  return scenario.name;
}

SweepResult run_sweep_task(const SweepRun& run) {
  SweepResult result;
  result.index = run.index;
  const auto start = std::chrono::steady_clock::now();
  try {
    const sim::Scenario scenario = load_run_scenario(run.scenario_file, run.overrides);
    result.scenario_name = scenario.name;
    result.metrics = simulate(scenario, run.controller).to_json();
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
