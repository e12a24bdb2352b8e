#include "semiactive/run/closed_loop_run.hpp"

#include <chrono>
#include <optional>

#include "semiactive/catalogue/controller_factory.hpp"

namespace semiactive::run {

std::unique_lock<std::mutex> lock_if_not_reentrant(const std::string& controller) {
  static std::mutex serial;
  const std::optional<realtime_catalogue::ControllerInfo> law = catalogue::find_controller(controller);
  if (law && law->serialised) return std::unique_lock<std::mutex>(serial);
  return {};
}

RunRecord run_scenario(const sim::Scenario& scenario, const std::string& controller,
                       const sim::RunOptions& options) {
  const std::unique_lock<std::mutex> lock = lock_if_not_reentrant(controller);
  const auto start = std::chrono::steady_clock::now();
  RunRecord record{sim::run_closed_loop(scenario, controller, options), {}, 0.0};
  record.metrics = metrics::closed_loop_metrics(record.log, scenario.vehicle);
  record.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return record;
}

}  // namespace semiactive::run
