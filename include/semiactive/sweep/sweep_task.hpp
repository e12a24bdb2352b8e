#pragma once
/// One run of a sweep on this thread: the scenario read with the run's overrides, the closed loop, its
/// metrics. Every executor (local threads now, a cluster's workers later) runs runs with these.
#include <cstddef>
#include <string>

#include <nlohmann/json.hpp>

#include "semiactive/sweep/sweep_run.hpp"

namespace semiactive::sweep {

struct SweepResult {
  std::size_t index = 0;      ///< the run's SweepRun::index
  std::string scenario_name;  ///< [scenario] name (empty when the scenario could not be read)
  /// metrics::ClosedLoopMetrics::to_json() of the run; null when the run failed.
  nlohmann::json metrics;
  double wall_time_s = 0.0;  ///< of the closed loop and the metrics
  std::string error;         ///< empty when the run succeeded
};

/// Sets up the run as run_sweep_task would (scenario with overrides, road, estimator, controller) without
/// simulating; returns the scenario's name. Throws the set-up's error ("file: key: reason").
std::string check_sweep_run(const SweepRun& run);

/// Runs the closed loop and computes its metrics. Never throws: a failure is a result with `error` set.
SweepResult run_sweep_task(const SweepRun& run);

/// The keys of ClosedLoopMetrics::to_json(), in its (alphabetical) order: the results' metric columns.
std::vector<std::string> metric_keys();

}  // namespace semiactive::sweep
