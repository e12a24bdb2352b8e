#pragma once
/// A primal log-barrier Newton solver for the condensed, box-constrained MPC QP
///
///   minimise 1/2 U'HU + g'U   subject to  lb <= U <= ub   (n = 4N variables, H > 0),
///
/// the real-time method of Wang and Boyd (fixed barrier weight, a few Newton steps, warm start) applied
/// to the condensed form: the dynamics are eliminated, so every iterate is feasible and each Newton
/// step is one n x n Cholesky factorisation (n = 40 for the default horizon) instead of a Riccati
/// recursion over 14 states. docs/mpc.md gives the measurement that made lpv-mpc use it.
///
/// Scaling: the variables are mapped to z = (U - lb) / (ub - lb) in (0, 1); the barrier weight k is
/// relative_kappa times the mean diagonal of the scaled Hessian, so relative_kappa is dimensionless. It is
/// not FMPC's kappa (FmpcSettings::kappa, the barrier weight itself in FMPC's scaled objective units): the
/// two solvers scale differently, so the same number gives different barriers (docs/architecture.md,
/// glossary).
/// The barrier problem solved is  f(z) = 1/2 z'Hz z + gz'z - k sum(log z + log(1 - z)).
/// All memory is allocated by the constructor; solve() does not allocate and does not throw.
#include <Eigen/Dense>

namespace semiactive::control {

struct CondensedBarrierSettings {
  double relative_kappa = 1e-3;  ///< barrier weight k / the mean scaled Hessian diagonal [-]; > 0
  int newton_steps = 5;          ///< at most this many Newton steps per solve; >= 1
  double tolerance = 1e-10;      ///< stop when the Newton decrement^2 / 2 (scaled objective units) is below
  /// ... or below this fraction of the barrier's duality gap 2 n k: the barrier minimiser is itself up
  /// to 2 n k from the QP optimum, so Newton steps beyond a small fraction of it buy no accuracy.
  /// 0: converge to `tolerance`.
  double gap_fraction = 1e-2;
  double margin = 1e-3;  ///< a warm start is pushed this far (scaled) inside the box
};

struct CondensedBarrierInfo {
  bool ok = false;           ///< false: the factorisation failed or a value was not finite
  int iterations = 0;        ///< Newton steps taken
  double decrement = 0.0;    ///< last Newton decrement^2 / 2 (scaled)
  double duality_gap = 0.0;  ///< 2 n k: bound on J(U) - J* at the barrier minimiser, caller's units
};

class CondensedBarrierSolver {
 public:
  /// n variables with bounds lb < ub (finite). Allocates. Throws std::invalid_argument on bad input.
  CondensedBarrierSolver(const Eigen::VectorXd& lb, const Eigen::VectorXd& ub, CondensedBarrierSettings s);

  /// Solves from `u` (warm start, projected inside the box; pass the box centre for a cold start) and
  /// overwrites `u` with the result, strictly inside the box. No allocation.
  CondensedBarrierInfo solve(const Eigen::MatrixXd& H, const Eigen::VectorXd& g,
                             Eigen::VectorXd& u) noexcept {
    return solve(H, g, u, s_.relative_kappa);
  }
  /// The same with `relative_kappa` (> 0, as settings().relative_kappa) instead of the
  /// settings' one: a barrier path follows decreasing weights from the previous solution.
  CondensedBarrierInfo solve(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, Eigen::VectorXd& u,
                             double relative_kappa) noexcept;

  /// Replaces the box by lb < ub (finite, the constructor's size): a trust region that moves with the
  /// plan. Returns false, the box unchanged, when they are not. No allocation.
  bool set_bounds(const Eigen::VectorXd& lb, const Eigen::VectorXd& ub) noexcept;

  const CondensedBarrierSettings& settings() const noexcept { return s_; }
  Eigen::Index size() const noexcept { return lb_.size(); }

 private:
  double barrier_objective(const Eigen::VectorXd& z, double k) const noexcept;
  /// Cholesky of kkt_ in place and dz_ = -kkt_^-1 grad_; false if kkt_ is not positive definite.
  bool factorise_and_solve() noexcept;
  CondensedBarrierSettings s_;
  Eigen::VectorXd lb_, width_;
  Eigen::MatrixXd hz_, kkt_;
  Eigen::VectorXd gz_, z_, grad_, dz_, trial_, hzz_, lambda_, hdz_;
};

}  // namespace semiactive::control
