#include "semiactive/control/mpc_qp_solver.hpp"

#include "semiactive/control/condensed_mpc_qp_solver.hpp"
#include "semiactive/control/stagewise_mpc_qp_solver.hpp"

namespace semiactive::control {

std::unique_ptr<MpcQpSolver> make_mpc_qp_solver(const MpcPredictionModel& prediction,
                                                MpcFormulation formulation, solver::SolveMode mode,
                                                const MpcSolverSettings& settings) {
  if (formulation == MpcFormulation::stagewise)
    return std::make_unique<StagewiseMpcQpSolver>(prediction, mode, settings);
  return std::make_unique<CondensedMpcQpSolver>(prediction, mode, settings);
}

}  // namespace semiactive::control
