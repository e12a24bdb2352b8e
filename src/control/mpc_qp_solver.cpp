#include "semiactive/control/mpc_qp_solver.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "semiactive/control/condensed_mpc_qp_solver.hpp"
#include "semiactive/control/stagewise_mpc_qp_solver.hpp"

namespace semiactive::control {

std::unique_ptr<MpcQpSolver> make_mpc_qp_solver(const MpcPredictionModel& prediction,
                                                MpcFormulation formulation, solver::SolveMode mode,
                                                const MpcSolverSettings& settings) {
  if (!(std::isfinite(settings.step_limit) && settings.step_limit > 0.0 && settings.step_limit <= 1.0))
    throw std::invalid_argument(
        "step_limit: must lie in (0, 1] (a fraction of c_max - c_min per period), got " +
        std::to_string(settings.step_limit));
  if (formulation == MpcFormulation::stagewise)
    return std::make_unique<StagewiseMpcQpSolver>(prediction, mode, settings);
  return std::make_unique<CondensedMpcQpSolver>(prediction, mode, settings);
}

}  // namespace semiactive::control
