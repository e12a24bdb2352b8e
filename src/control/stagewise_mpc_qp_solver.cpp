#include "semiactive/control/stagewise_mpc_qp_solver.hpp"

#include <stdexcept>

namespace semiactive::control {

namespace {

solver::FmpcSettings fmpc_settings(solver::SolveMode mode, const MpcSolverSettings& s) {
  if (mode == solver::SolveMode::accurate) return solver::FmpcSettings::accurate(s.tolerance);
  // The stage Hessians are sums of squares: PSD by construction (mpc_prediction_model_test checks it),
  // and rank deficient, which the solver's check (Schur complement Q - S'R^-1 S, one eigen-decomposition
  // per stage) accepts. S and R change with rho every period, so the check would run in every solve;
  // the real-time path skips it (R > 0 is still checked), the accurate yardstick keeps it.
  solver::FmpcSettings f = solver::FmpcSettings::real_time(s.stagewise_kappa, s.newton_steps);
  f.check_convexity = false;
  return f;
}

const MpcPredictionModel& unblocked(const MpcPredictionModel& prediction) {
  if (prediction.blocked())
    throw std::invalid_argument(
        "formulation: \"stagewise\" has one move per period; input blocking (input_blocks < horizon) needs "
        "\"condensed\"");
  return prediction;
}

}  // namespace

StagewiseMpcQpSolver::StagewiseMpcQpSolver(const MpcPredictionModel& prediction, solver::SolveMode mode,
                                           const MpcSolverSettings& settings)
    : prediction_(unblocked(prediction)),
      mode_(mode),
      qp_(prediction.make_qp()),
      solver_(qp_.dims, fmpc_settings(mode, settings)),
      warm_(qp_.dims),
      u_(Eigen::VectorXd::Zero(prediction.variables())),
      step_radius_(settings.step_limit * (prediction.bounds().c_max - prediction.bounds().c_min)),
      trust_region_(settings.step_limit < 1.0) {}

MpcSolveReport StagewiseMpcQpSolver::solve(MpcPredictionModel::State x, const RoadSequence& road,
                                           const SchedulingSequence& rho, bool warm) noexcept {
  if (rho.cols() != prediction_.horizon() || road.cols() != prediction_.horizon() ||
      x.size() != prediction_.states()) {
    return MpcSolveReport{};  // invalid_data: a schedule, road or state of the wrong size
  }
  prediction_.update(qp_, x, road, rho);
  if (trust_region_) {
    // Each move within the radius of the last plan shifted (of nominal damping cold), inside the box.
    for (int k = 0; k < prediction_.horizon(); ++k) {
      model::CornerVector centre = model::CornerVector::Zero();
      if (warm) centre = warm_.u[k].head<4>();
      qp_.lbu[k] = prediction_.lower().cwiseMax((centre.array() - step_radius_).matrix());
      qp_.ubu[k] = prediction_.upper().cwiseMin((centre.array() + step_radius_).matrix());
    }
  }
  solver::MatrixChanges scheduled = solver::MatrixChanges::none();
  scheduled.B = scheduled.S = scheduled.R = true;
  scheduled.A = scheduled.Q = prediction_.moving_valve();
  info_ = warm && mode_ == solver::SolveMode::real_time ? solver_.solve(qp_, warm_, scheduled)
                                                        : solver_.solve(qp_, scheduled);
  MpcSolveReport report{info_.status, info_.iterations, info_.duality_gap};
  if (!solver::usable_as_command(info_.status)) return report;
  const solver::OcpQpSolution& solution = solver_.solution();
  for (int k = 0; k < prediction_.horizon(); ++k) u_.segment<4>(4 * k) = solution.u[k].head<4>();
  warm_ = solution;  // same sizes: no allocation
  warm_.shift();
  return report;
}

void StagewiseMpcQpSolver::stagewise_form(MpcPredictionModel::State, const RoadSequence&,
                                          const SchedulingSequence&, solver::OcpQp& qp,
                                          solver::OcpQpSolution& solution,
                                          solver::FmpcInfo& info) const noexcept {
  qp = qp_;  // same sizes: element-wise copies, no allocation
  solution = solver_.solution();
  info = info_;
}

}  // namespace semiactive::control
