#pragma once
/// The MPC QP in stage-wise form (solver::OcpQp over the N stages, one move per period) solved by FMPC:
///   - real time: FMPC's real-time mode, barrier weight `stagewise_kappa` (in FMPC's scaled objective
///     units), at most `newton_steps` Newton steps, warm started from the last primal-dual solution
///     shifted by one period;
///   - accurate: FMPC's primal-dual interior point to `tolerance`, from a cold start (warm-starting it
///     with the shifted duals ends at the iteration limit).
/// The status is FMPC's. The scheduling rewrites B, S and R (and the vectors) every period, and the
/// solver is told so (solver::MatrixChanges); A and Q are those of make_qp() (but under a moving valve).
/// With `step_limit` < 1 each stage's box is the damping range met with the trust region about the
/// last solution's move shifted by a period (about nominal damping cold; the accurate mode's solver starts
/// cold, its trust region is the same).
#include "semiactive/control/mpc_qp_solver.hpp"
#include "semiactive/solver/fmpc_solver.hpp"

namespace semiactive::control {

class StagewiseMpcQpSolver final : public MpcQpSolver {
 public:
  /// Throws std::invalid_argument for a blocked prediction (input blocking needs the condensed form).
  StagewiseMpcQpSolver(const MpcPredictionModel& prediction, solver::SolveMode mode,
                       const MpcSolverSettings& settings);

  MpcFormulation formulation() const noexcept override { return MpcFormulation::stagewise; }
  solver::SolveMode mode() const noexcept override { return mode_; }
  MpcSolveReport solve(MpcPredictionModel::State x, const RoadSequence& road, const SchedulingSequence& rho,
                       bool warm) noexcept override;
  const Eigen::VectorXd& plan() const noexcept override { return u_; }
  void reset() noexcept override { u_.setZero(); }
  void stagewise_form(MpcPredictionModel::State x, const RoadSequence& road, const SchedulingSequence& rho,
                      solver::OcpQp& qp, solver::OcpQpSolution& solution,
                      solver::FmpcInfo& info) const noexcept override;

  const solver::FmpcSolver& fmpc() const noexcept { return solver_; }
  const solver::FmpcInfo& info() const noexcept { return info_; }  ///< of the last solve
  const solver::OcpQp& qp() const noexcept { return qp_; }         ///< of the last solve

 private:
  const MpcPredictionModel& prediction_;
  solver::SolveMode mode_;
  solver::OcpQp qp_;
  solver::FmpcSolver solver_;
  solver::OcpQpSolution warm_;
  solver::FmpcInfo info_;
  Eigen::VectorXd u_;
  double step_radius_;  // step_limit (c_max - c_min) [N s/m]
  bool trust_region_;   // step_limit < 1: the stages' boxes follow the shifted plan
};

}  // namespace semiactive::control
