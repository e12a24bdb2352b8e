#include "semiactive/control/condensed_mpc_qp_solver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace semiactive::control {

namespace {

// The barrier path of the accurate mode: relative_kappa = 1e-2, 1e-3, ..., 1e-10.
constexpr double kPathStart = 1e-2, kPathEnd = 1e-10;

CondensedBarrierSettings barrier_settings(solver::SolveMode mode, const MpcSolverSettings& s) {
  CondensedBarrierSettings c;
  c.relative_kappa = s.relative_kappa;
  c.newton_steps = s.newton_steps;
  c.gap_fraction = s.gap_fraction;
  if (mode == solver::SolveMode::accurate) {  // each barrier problem of the path solved to convergence
    c.newton_steps = 100;
    c.gap_fraction = 0.0;
    c.tolerance = 1e-13;
  }
  return c;
}

Eigen::VectorXd repeat(const model::CornerVector& v, int n) {
  return v.replicate(n, 1);
}

}  // namespace

CondensedMpcQpSolver::CondensedMpcQpSolver(const MpcPredictionModel& prediction, solver::SolveMode mode,
                                           const MpcSolverSettings& settings)
    : prediction_(prediction),
      mode_(mode),
      tolerance_(settings.tolerance),
      barrier_(repeat(prediction.lower(), prediction.blocks()),
               repeat(prediction.upper(), prediction.blocks()), barrier_settings(mode, settings)),
      h_(Eigen::MatrixXd::Zero(prediction.variables(), prediction.variables())),
      g_(Eigen::VectorXd::Zero(prediction.variables())),
      u_(Eigen::VectorXd::Zero(prediction.variables())),
      lower_(repeat(prediction.lower(), prediction.blocks())),
      upper_(repeat(prediction.upper(), prediction.blocks())),
      gradient_(Eigen::VectorXd::Zero(prediction.variables())),
      active_lower_(lower_),
      active_upper_(upper_),
      step_radius_(settings.step_limit * (prediction.bounds().c_max - prediction.bounds().c_min)),
      trust_region_(settings.step_limit < 1.0),
      work_(prediction.make_condense_workspace()) {}

void CondensedMpcQpSolver::shift_plan() noexcept {
  const std::vector<int>& lengths = prediction_.block_lengths();
  for (std::size_t b = 0; b + 1 < lengths.size(); ++b) {
    if (lengths[b] == 1)
      u_.segment<4>(4 * static_cast<Eigen::Index>(b)) = u_.segment<4>(4 * static_cast<Eigen::Index>(b + 1));
  }
}

MpcSolveReport CondensedMpcQpSolver::solve(MpcPredictionModel::State x, const RoadSequence& road,
                                           const SchedulingSequence& rho, bool warm) noexcept {
  if (rho.cols() != prediction_.horizon() || road.cols() != prediction_.horizon() ||
      x.size() != prediction_.states()) {
    report_ = MpcSolveReport{};  // invalid_data: a schedule, road or state of the wrong size
    return report_;
  }
  prediction_.condense(x, road, rho, h_, g_, work_);
  if (warm)
    shift_plan();
  else
    u_.setZero();  // nominal damping (inside the box: c_min < c_nom < c_max)
  if (trust_region_) {
    // Each move within the radius of the shifted plan (which lies inside the box: the boxes meet).
    active_lower_ = lower_.cwiseMax((u_.array() - step_radius_).matrix());
    active_upper_ = upper_.cwiseMin((u_.array() + step_radius_).matrix());
    if (!barrier_.set_bounds(active_lower_, active_upper_)) {
      report_ = MpcSolveReport{};
      report_.status = solver::SolverStatus::numerical_failure;
      return report_;
    }
  }
  MpcSolveReport report;
  if (mode_ == solver::SolveMode::real_time) {
    barrier_info_ = barrier_.solve(h_, g_, u_);
    report.status =
        barrier_info_.ok ? solver::SolverStatus::approximate : solver::SolverStatus::numerical_failure;
  } else {
    int iterations = 0;
    for (double relative_kappa = kPathStart; relative_kappa >= 0.5 * kPathEnd; relative_kappa *= 0.1) {
      barrier_info_ = barrier_.solve(h_, g_, u_, relative_kappa);
      iterations += barrier_info_.iterations;
      if (!barrier_info_.ok) break;
    }
    barrier_info_.iterations = iterations;
    report.status = !barrier_info_.ok       ? solver::SolverStatus::numerical_failure
                    : kkt_conditions_hold() ? solver::SolverStatus::solved
                                            : solver::SolverStatus::iteration_limit;
  }
  report.iterations = barrier_info_.iterations;
  report.duality_gap = mode_ == solver::SolveMode::accurate ? certified_gap_ : barrier_info_.duality_gap;
  report_ = report;
  return report;
}

bool CondensedMpcQpSolver::kkt_conditions_hold() noexcept {
  // The box QP's multipliers read off the gradient, lam_l = max(grad J, 0) and lam_u = max(-grad J, 0),
  // meet stationarity exactly, so by weak duality J(U) - J* <= sum lam_l (U - lb) + lam_u (ub - U):
  // a certificate at the plan itself. (The barrier's own multipliers k / slack are not used: near an
  // upper bound the slack ub - U has lost most of its digits to rounding.)
  gradient_.noalias() = h_ * u_;
  const double objective = 0.5 * u_.dot(gradient_) + g_.dot(u_);
  gradient_ += g_;
  double gap = 0.0;
  for (Eigen::Index i = 0; i < u_.size(); ++i)
    gap += std::fmax(gradient_(i), 0.0) * (u_(i) - active_lower_(i)) +
           std::fmax(-gradient_(i), 0.0) * (active_upper_(i) - u_(i));
  certified_gap_ = gap;
  relative_gap_ =
      gap == 0.0 ? 0.0 : gap / std::fmax(std::fmax(std::abs(objective), std::abs(u_.dot(gradient_))), 1e-300);
  return std::isfinite(relative_gap_) && relative_gap_ <= tolerance_;
}

void CondensedMpcQpSolver::stagewise_form(MpcPredictionModel::State x, const RoadSequence& road,
                                          const SchedulingSequence& rho, solver::OcpQp& qp,
                                          solver::OcpQpSolution& solution,
                                          solver::FmpcInfo& info) const noexcept {
  // The stage-wise form of the QP just solved, and the plan simulated through it.
  prediction_.update(qp, x, road, rho);
  solution.x[0] = qp.x0;
  const std::vector<int>& lengths = prediction_.block_lengths();
  for (int k = 0, b = 0, left = lengths[0]; k < prediction_.horizon(); ++k) {
    if (left == 0) left = lengths[static_cast<std::size_t>(++b)];
    --left;
    solution.u[k] = u_.segment<4>(4 * b);
    qp.lbu[k] = active_lower_.segment<4>(4 * b);
    qp.ubu[k] = active_upper_.segment<4>(4 * b);
    solution.x[k + 1].noalias() = qp.A[k] * solution.x[k];
    solution.x[k + 1].noalias() += qp.B[k] * solution.u[k];
    solution.x[k + 1] += qp.b[k];
  }
  solution.has_duals = false;
  info = {};
  info.status = report_.status;
  info.iterations = report_.iterations;
  info.objective = solver::objective(qp, solution);
  info.duality_gap = report_.duality_gap;
  // The states are the plan's own: no dynamics defect. The accurate mode's multipliers meet
  // stationarity by construction; the real-time mode's KKT conditions were not evaluated: not known
  // rather than zero.
  const double unknown = std::numeric_limits<double>::quiet_NaN();
  const bool checked = mode_ == solver::SolveMode::accurate;
  info.dual_residual = info.relative_dual_residual = checked ? 0.0 : unknown;
  info.relative_duality_gap = checked ? relative_gap_ : unknown;
}

}  // namespace semiactive::control
