#pragma once
/// One closed-loop run as every command and the sweep make it: the simulator's two logs, the metrics read
/// from the plant-rate log and the wall time they took. `simulate`, `compare`, `study`, `sweep`, `hil` and
/// the Python module all run through `run_scenario`, so that a run's numbers do not depend on who asked.
#include <mutex>
#include <string>

#include "semiactive/metrics/closed_loop_metrics.hpp"
#include "semiactive/sim/closed_loop.hpp"
#include "semiactive/sim/scenario.hpp"

namespace semiactive::run {

struct RunRecord {
  metrics::ClosedLoopLog log;
  metrics::ClosedLoopMetrics metrics;
  double wall_time_s = 0.0;  ///< of the closed loop and the metrics
};

/// A law whose solver need not be re-entrant (the catalogue's ControllerInfo::serialised: IPOPT with MUMPS)
/// holds this process-wide lock over its run, whatever the number of threads; for every other law the lock
/// is empty.
std::unique_lock<std::mutex> lock_if_not_reentrant(const std::string& controller);

/// Runs `controller` on the scenario (under lock_if_not_reentrant) and computes its metrics with the
/// scenario's vehicle. Throws what the set-up or the run throws.
RunRecord run_scenario(const sim::Scenario& scenario, const std::string& controller,
                       const sim::RunOptions& options = {});

}  // namespace semiactive::run
