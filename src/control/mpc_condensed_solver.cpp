#include "semiactive/control/mpc_condensed_solver.hpp"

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
  if (!(s.kappa > 0.0) || s.newton_steps < 1 || !(s.tolerance > 0.0) || !(s.margin > 0.0 && s.margin < 0.5))
    throw std::invalid_argument("condensed solver: settings out of range");
  hz_.setZero(n, n);
  kkt_.setZero(n, n);
  gz_.setZero(n);
  z_.setZero(n);
  grad_.setZero(n);
  dz_.setZero(n);
  trial_.setZero(n);
  hzz_.setZero(n);
  llt_ = Eigen::LLT<Eigen::MatrixXd>(n);
}

double CondensedBarrierSolver::barrier_objective(const Eigen::VectorXd& z, double k) const noexcept {
  double b = 0.0;
  for (Eigen::Index i = 0; i < z.size(); ++i) b += std::log(z(i)) + std::log1p(-z(i));
  return 0.5 * z.dot(hz_ * z) + gz_.dot(z) - k * b;
}

CondensedBarrierInfo CondensedBarrierSolver::solve(const Eigen::MatrixXd& H, const Eigen::VectorXd& g,
                                                   Eigen::VectorXd& u) noexcept {
  CondensedBarrierInfo info;
  const Eigen::Index n = size();
  // U = lb + W z:  Hz = W H W,  gz = W (g + H lb).
  hz_ = width_.asDiagonal() * H * width_.asDiagonal();
  hzz_.noalias() = H * lb_;
  gz_ = width_.cwiseProduct(g + hzz_);
  const double k = s_.kappa * hz_.diagonal().mean();
  if (!(std::isfinite(k) && k > 0.0) || !gz_.allFinite()) return info;
  info.duality_gap = 2.0 * static_cast<double>(n) * k;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double z = (u(i) - lb_(i)) / width_(i);
    z_(i) = std::isfinite(z) ? std::fmin(std::fmax(z, s_.margin), 1.0 - s_.margin) : 0.5;
  }
  double f = barrier_objective(z_, k);
  for (int it = 0; it < s_.newton_steps; ++it) {
    hzz_.noalias() = hz_ * z_;
    kkt_ = hz_;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double a = 1.0 / z_(i), b = 1.0 / (1.0 - z_(i));
      grad_(i) = hzz_(i) + gz_(i) - k * a + k * b;
      kkt_(i, i) += k * (a * a + b * b);
    }
    llt_.compute(kkt_);
    if (llt_.info() != Eigen::Success) return info;
    dz_ = -grad_;
    llt_.solveInPlace(dz_);
    const double slope = grad_.dot(dz_);  // -decrement^2
    info.iterations = it + 1;
    info.decrement = -0.5 * slope;
    if (!std::isfinite(slope)) return info;
    if (info.decrement < s_.tolerance) break;
    // Largest step keeping 1% of the distance to the bounds, then backtracking (Armijo).
    double t = 1.0;
    for (Eigen::Index i = 0; i < n; ++i) {
      if (dz_(i) < 0.0) t = std::fmin(t, -0.99 * z_(i) / dz_(i));
      if (dz_(i) > 0.0) t = std::fmin(t, 0.99 * (1.0 - z_(i)) / dz_(i));
    }
    // Along the step the quadratic part is exact in t: q(z + t dz) = q(z) + t (Hz z + gz)'dz + t^2/2 dz'Hz
    // dz, so each trial costs O(n) (the logarithms), not a matrix-vector product.
    trial_.noalias() = hz_ * dz_;
    const double curvature = dz_.dot(trial_), linear = (hzz_ + gz_).dot(dz_);
    const double q0 = 0.5 * z_.dot(hzz_) + gz_.dot(z_);
    double ft = f;
    for (int ls = 0; ls < 30; ++ls) {
      if (ls > 0) t *= 0.5;
      double b = 0.0;
      for (Eigen::Index i = 0; i < n; ++i) {
        const double zi = z_(i) + t * dz_(i);
        b += std::log(zi) + std::log1p(-zi);
      }
      ft = q0 + t * linear + 0.5 * t * t * curvature - k * b;
      if (ft <= f + 0.01 * t * slope) break;
    }
    if (!(ft <= f)) break;  // no decrease possible at rounding level: done
    z_ += t * dz_;
    f = ft;
  }
  u = lb_ + width_.cwiseProduct(z_);
  info.ok = u.allFinite();
  return info;
}

}  // namespace semiactive::control
