#include "semiactive/control/condensed_barrier_solver.hpp"

#include <cmath>
#include <stdexcept>

namespace semiactive::control {

CondensedBarrierSolver::CondensedBarrierSolver(const Eigen::VectorXd& lb, const Eigen::VectorXd& ub,
                                               CondensedBarrierSettings s)
    : s_(s), lb_(lb), width_(ub - lb) {
  const Eigen::Index n = lb.size();
  if (n < 1 || ub.size() != n) throw std::invalid_argument("condensed solver: bound sizes");
  if (!lb.allFinite() || !ub.allFinite() || !(width_.minCoeff() > 0.0))
    throw std::invalid_argument("condensed solver: bounds must be finite with lb < ub");
  if (!(s.relative_kappa > 0.0) || s.newton_steps < 1 || !(s.tolerance > 0.0) || !(s.gap_fraction >= 0.0) ||
      !(s.margin > 0.0 && s.margin < 0.5))
    throw std::invalid_argument("condensed solver: settings out of range");
  hz_.setZero(n, n);
  kkt_.setZero(n, n);
  gz_.setZero(n);
  z_.setZero(n);
  grad_.setZero(n);
  dz_.setZero(n);
  trial_.setZero(n);
  hzz_.setZero(n);
  lambda_.setZero(n);
  hdz_.setZero(n);
}

bool CondensedBarrierSolver::set_bounds(const Eigen::VectorXd& lb, const Eigen::VectorXd& ub) noexcept {
  if (lb.size() != size() || ub.size() != size() || !lb.allFinite() || !ub.allFinite() ||
      !((ub - lb).minCoeff() > 0.0))
    return false;
  lb_ = lb;
  width_ = ub - lb;
  return true;
}

namespace {

// Halvings of the step in the line search: bounded work per Newton step. 2^-20 of a step that cannot
// decrease the barrier objective is a step at rounding level; the loop then stops (no decrease).
constexpr int kMaxBacktracks = 20;

// sum_i log z_i + log(1 - z_i) = sum_i log(z_i (1 - z_i)), z in (0, 1): one vectorised logarithm per
// variable (Eigen's packet log) instead of two scalar ones; it is the inner loop of the line search.
double log_barrier(const Eigen::VectorXd& z) noexcept {
  return (z.array() * (1.0 - z.array())).log().sum();
}

}  // namespace

double CondensedBarrierSolver::barrier_objective(const Eigen::VectorXd& z, double k) const noexcept {
  return 0.5 * z.dot(hzz_) + gz_.dot(z) - k * log_barrier(z);  // hzz_ = Hz z
}

bool CondensedBarrierSolver::factorise_and_solve() noexcept {
  // Eigen's unblocked (left-looking, matrix-vector) Cholesky: at the condensed QP's size it is faster
  // than Eigen::LLT, whose blocked algorithm packs panels for its matrix-matrix kernel (docs/mpc.md,
  // "Eigen's unblocked Cholesky"). Only the lower triangle of kkt_ is read and overwritten by L.
  if (Eigen::internal::llt_inplace<double, Eigen::Lower>::unblocked(kkt_) != -1) return false;
  dz_ = -grad_;
  kkt_.triangularView<Eigen::Lower>().solveInPlace(dz_);
  kkt_.triangularView<Eigen::Lower>().adjoint().solveInPlace(dz_);
  return true;
}

CondensedBarrierInfo CondensedBarrierSolver::solve(const Eigen::MatrixXd& H, const Eigen::VectorXd& g,
                                                   Eigen::VectorXd& u, double relative_kappa) noexcept {
  CondensedBarrierInfo info;
  const Eigen::Index n = size();
  // U = lb + W z:  Hz = W H W,  gz = W (g + H lb).
  hz_ = width_.asDiagonal() * H * width_.asDiagonal();
  hzz_.noalias() = H * lb_;
  gz_ = width_.cwiseProduct(g + hzz_);
  const double k = relative_kappa * hz_.diagonal().mean();
  if (!(std::isfinite(k) && k > 0.0) || !gz_.allFinite()) return info;
  info.duality_gap = 2.0 * static_cast<double>(n) * k;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double z = (u(i) - lb_(i)) / width_(i);
    z_(i) = std::isfinite(z) ? std::fmin(std::fmax(z, s_.margin), 1.0 - s_.margin) : 0.5;
  }
  const double stop = std::fmax(s_.tolerance, s_.gap_fraction * info.duality_gap);
  // The one matrix-vector product of the solve: afterwards Hz z is updated from Hz dz, which the Newton
  // system gives for free (Hz dz = -grad - Lambda dz).
  hzz_.noalias() = hz_ * z_;
  double f = barrier_objective(z_, k);
  for (int it = 0; it < s_.newton_steps; ++it) {
    const auto a = z_.array().inverse();
    const auto b = (1.0 - z_.array()).inverse();
    grad_ = hzz_ + gz_ + k * (b - a).matrix();
    lambda_ = k * (a.square() + b.square()).matrix();
    kkt_.triangularView<Eigen::Lower>() = hz_;
    kkt_.diagonal() += lambda_;
    if (!factorise_and_solve()) return info;
    const double slope = grad_.dot(dz_);  // -decrement^2
    info.iterations = it + 1;
    info.decrement = -0.5 * slope;
    if (!std::isfinite(slope)) return info;
    if (info.decrement < stop) break;
    // Largest step keeping 1% of the distance to the bounds, then backtracking (Armijo).
    double t = 1.0;
    for (Eigen::Index i = 0; i < n; ++i) {
      if (dz_(i) < 0.0) t = std::fmin(t, -0.99 * z_(i) / dz_(i));
      if (dz_(i) > 0.0) t = std::fmin(t, 0.99 * (1.0 - z_(i)) / dz_(i));
    }
    // Along the step the quadratic part is exact in t: q(z + t dz) = q(z) + t (Hz z + gz)'dz + t^2/2 dz'Hz
    // dz, so each trial costs O(n) (the logarithms), not a matrix-vector product.
    hdz_ = -grad_ - lambda_.cwiseProduct(dz_);  // = Hz dz
    const double curvature = dz_.dot(hdz_);
    const double linear = (hzz_ + gz_).dot(dz_);
    const double q0 = 0.5 * z_.dot(hzz_) + gz_.dot(z_);
    double ft = f;
    for (int ls = 0; ls < kMaxBacktracks; ++ls) {
      if (ls > 0) t *= 0.5;
      trial_ = z_ + t * dz_;
      ft = q0 + t * linear + 0.5 * t * t * curvature - k * log_barrier(trial_);
      if (ft <= f + 0.01 * t * slope) break;
    }
    if (!(ft <= f)) break;  // no decrease possible at rounding level: done
    z_ += t * dz_;
    hzz_ += t * hdz_;
    f = ft;
  }
  u = lb_ + width_.cwiseProduct(z_);
  info.ok = u.allFinite();
  return info;
}

}  // namespace semiactive::control
