#pragma once
/// Shared by the commands that run scenarios: run one controller, save its log and metrics.
#include <filesystem>
#include <string>

#include "semiactive/metrics/closed_loop_metrics.hpp"
#include "semiactive/sim/closed_loop.hpp"

namespace semiactive::apps {

struct RunOutput {
  metrics::ClosedLoopMetrics metrics;
  std::filesystem::path csv, json;
};

/// The configuration that produced a run, as JSON.
nlohmann::json scenario_json(const sim::Scenario& s, const std::string& controller);

/// Runs `controller` on the scenario, writes <out>/<controller>.csv and .json; progress on stderr.
/// `options` may bring its own estimator and controller factories (empty: estimator_factory() and the
/// named law); its progress is replaced when show_progress.
RunOutput run_and_save(const sim::Scenario& scenario, const std::string& controller,
                       const std::filesystem::path& out, bool show_progress, sim::RunOptions options = {});

/// Writes the run's CSV log at the rate the scenario asks for ([plant] log).
void write_log(const sim::Scenario& scenario, const sim::ClosedLoopLog& log,
               const std::filesystem::path& csv);

/// The estimator the scenario asks for (true state or the extended observer).
sim::EstimatorFactory estimator_factory();

}  // namespace semiactive::apps
