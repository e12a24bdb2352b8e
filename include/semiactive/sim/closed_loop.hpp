#pragma once
/// One closed-loop run: scenario -> road -> plant -> sensors -> estimator -> controller -> damper -> plant,
/// every Ts, the plant integrated at its fine step in between; a log row per control step.
#include <functional>
#include <memory>
#include <string>
#include <string_view>

#include "semiactive/sim/scenario.hpp"
#include "semiactive/sim/simulation_log.hpp"
#include "semiactive/sim/state_estimator.hpp"

namespace semiactive::sim {

/// Builds the estimator a scenario asks for (true state, or an observer).
using EstimatorFactory =
    std::function<std::unique_ptr<StateEstimator>(const Scenario&, const model::FullCarModel&)>;

struct RunOptions {
  /// Called with the fraction done (0..1) about every 10 % of the run; may be empty.
  std::function<void(double)> progress;
  /// When empty: make_state_estimator (the true state, the extended observer or the Kalman filter).
  EstimatorFactory estimator;
};

/// Runs the scenario with the named controller (settings from the scenario's [controllers.<name>]).
SimulationLog run_closed_loop(const Scenario& scenario, std::string_view controller,
                              const RunOptions& options = {});

/// The column names of the log, in order.
std::vector<std::string> log_columns();

}  // namespace semiactive::sim
