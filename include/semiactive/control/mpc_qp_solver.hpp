#pragma once
/// The one interface through which the LPV MPC solves the QP of a period (mpc_prediction_model.hpp),
/// whatever the formulation:
///   - condensed (condensed_mpc_qp_solver.hpp): the dynamics eliminated, the 4B block moves in their box,
///     a primal barrier Newton method (CondensedBarrierSolver);
///   - stage-wise (stagewise_mpc_qp_solver.hpp): the OcpQp over the N stages, FMPC (solver::FmpcSolver).
/// Each runs in real time (a fixed barrier weight, at most `newton_steps` Newton steps, warm start) or
/// accurate (solved to `tolerance`). The settings are MpcSolverSettings, each field with one meaning.
///
/// Every solve ends with a solver::SolverStatus, and solver::usable_as_command(status) alone decides
/// whether its first move may be applied: solved only where the KKT conditions were checked to the
/// tolerance, approximate for a real-time end, iteration_limit for an accurate solve that did not get
/// there, numerical_failure (or a data status) when there is nothing to apply.
#include <memory>

#include <Eigen/Dense>

#include "semiactive/control/mpc_prediction_model.hpp"
#include "semiactive/control/mpc_settings.hpp"
#include "semiactive/solver/fmpc_info.hpp"
#include "semiactive/solver/ocp_qp.hpp"
#include "semiactive/solver/ocp_qp_solution.hpp"
#include "semiactive/solver/solve_mode.hpp"
#include "semiactive/solver/solver_status.hpp"

namespace semiactive::control {

/// The form of the QP handed to the solver.
enum class MpcFormulation { condensed, stagewise };

/// The outcome of one period's solve, the same for every formulation.
struct MpcSolveReport {
  solver::SolverStatus status = solver::SolverStatus::invalid_data;
  /// Newton steps (real time; summed over the barrier path of the condensed accurate mode) or
  /// interior-point iterations (FMPC accurate mode).
  int iterations = 0;
  /// A bound on J(plan) - J* for a plan that meets the dynamics (the barrier's m kappa, or the sum of
  /// multiplier x slack) [the cost's units].
  double duality_gap = 0.0;
};

class MpcQpSolver {
 public:
  virtual ~MpcQpSolver() = default;

  virtual MpcFormulation formulation() const noexcept = 0;
  virtual solver::SolveMode mode() const noexcept = 0;

  /// Solves the QP of the prediction state x (MpcPredictionModel::states()), the road over the horizon
  /// (4 x N) [m] and the schedule rho (4 x N) [m/s] (the dampers' authority phi over the horizon; with
  /// frozen scheduling its columns are equal). With `warm`, from the last
  /// plan shifted by one period; else from nominal damping. The plan is then plan(). No allocation, no
  /// exception.
  virtual MpcSolveReport solve(MpcPredictionModel::State x, const RoadSequence& road,
                               const SchedulingSequence& rho, bool warm) noexcept = 0;
  /// The block moves delta_c of the last solve (4B) [N s/m]; zero after construction and reset().
  virtual const Eigen::VectorXd& plan() const noexcept = 0;
  virtual void reset() noexcept = 0;

  /// The QP of the last solve in stage-wise form (`qp` as made by MpcPredictionModel::make_qp(), x,
  /// road and rho those of the solve), the solver's point on it (for the condensed form: the plan and
  /// the states it gives, without multipliers) and its info, as the QP dumps write them. No allocation.
  virtual void stagewise_form(MpcPredictionModel::State x, const RoadSequence& road,
                              const SchedulingSequence& rho, solver::OcpQp& qp,
                              solver::OcpQpSolution& solution, solver::FmpcInfo& info) const noexcept = 0;
};

/// The solver of `prediction`'s QP in that formulation and mode; `prediction` must outlive it.
/// Allocates everything the solves need. Throws std::invalid_argument for the stage-wise formulation of
/// a blocked prediction (one move per period) or a setting out of range ("step_limit: ..." for a trust
/// region outside (0, 1]).
std::unique_ptr<MpcQpSolver> make_mpc_qp_solver(const MpcPredictionModel& prediction,
                                                MpcFormulation formulation, solver::SolveMode mode,
                                                const MpcSolverSettings& settings);

}  // namespace semiactive::control
