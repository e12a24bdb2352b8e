#pragma once
/// The MPC QP in condensed form, J(U) = 1/2 U'HU + g'U over the block moves U (4B) in their box,
/// solved by CondensedBarrierSolver:
///   - real time: `relative_kappa` (key `kappa`), at most `newton_steps` Newton steps, stopping early at
///     `gap_fraction` of the barrier's gap; warm started from the last plan, where a one-period block
///     takes the next block's move and a longer block, which the next period still mostly covers,
///     keeps its own. Status approximate.
///   - with `step_limit` < 1 (both modes) the box of each solve is the damping range met with the trust
///     region of radius step_limit (c_max - c_min) about that shifted plan (about nominal damping cold).
///   - accurate: the barrier path, relative_kappa divided by 10 from 1e-2 down to 1e-10, each barrier problem
///     solved to convergence from the last one's minimiser. Status solved when the plan is certified
///     optimal to `tolerance`: with the multipliers read off the gradient (lam_l = max(grad J, 0),
///     lam_u = max(-grad J, 0), stationarity then exact) the gap sum lam x slack, a bound on
///     J(plan) - J*, relative to max(|J|, |U' grad J|) as FMPC's; else iteration_limit.
/// A failed factorisation or a non-finite plan is numerical_failure.
#include "semiactive/control/condensed_barrier_solver.hpp"
#include "semiactive/control/mpc_qp_solver.hpp"

namespace semiactive::control {

class CondensedMpcQpSolver final : public MpcQpSolver {
 public:
  CondensedMpcQpSolver(const MpcPredictionModel& prediction, solver::SolveMode mode,
                       const MpcSolverSettings& settings);

  MpcFormulation formulation() const noexcept override { return MpcFormulation::condensed; }
  solver::SolveMode mode() const noexcept override { return mode_; }
  MpcSolveReport solve(MpcPredictionModel::State x, const RoadSequence& road, const SchedulingSequence& rho,
                       bool warm) noexcept override;
  const Eigen::VectorXd& plan() const noexcept override { return u_; }
  void reset() noexcept override { u_.setZero(); }
  void stagewise_form(MpcPredictionModel::State x, const RoadSequence& road, const SchedulingSequence& rho,
                      solver::OcpQp& qp, solver::OcpQpSolution& solution,
                      solver::FmpcInfo& info) const noexcept override;

  const CondensedBarrierSolver& barrier_solver() const noexcept { return barrier_; }
  /// The barrier solver's account of the last solve (of the path's last barrier problem, with the
  /// iterations summed over the path).
  const CondensedBarrierInfo& barrier_info() const noexcept { return barrier_info_; }
  /// Accurate mode: the certified gap of the last solve, and relative as FmpcInfo's (0 in real time).
  double certified_gap() const noexcept { return certified_gap_; }
  double relative_duality_gap() const noexcept { return relative_gap_; }

 private:
  void shift_plan() noexcept;
  /// The optimality certificate of the box QP at u_; true when it holds to the tolerance.
  bool kkt_conditions_hold() noexcept;

  const MpcPredictionModel& prediction_;
  solver::SolveMode mode_;
  double tolerance_;
  CondensedBarrierSolver barrier_;
  CondensedBarrierInfo barrier_info_;
  Eigen::MatrixXd h_;
  Eigen::VectorXd g_, u_, lower_, upper_, gradient_;
  Eigen::VectorXd active_lower_, active_upper_;  // the box of the last solve: the trust region's, or the box
  double step_radius_;                           // step_limit (c_max - c_min) [N s/m]
  bool trust_region_;                            // step_limit < 1
  MpcPredictionModel::CondenseWorkspace work_;
  MpcSolveReport report_;
  double certified_gap_ = 0.0, relative_gap_ = 0.0;
};

}  // namespace semiactive::control
