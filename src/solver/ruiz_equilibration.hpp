#pragma once
/// Internal: the scaling of an OcpQp by Ruiz equilibration of its KKT matrix (Ruiz 2001, as OSQP does),
/// one scale per state and per input for the whole horizon, and one for the objective.
///
/// The scaled problem has x = dx .* xs, u = du .* us and objective cost * f. Each pass divides every column
/// of the KKT matrix [H C'; C 0] (H: the stage Hessians [Q S'; S R] of the free variables x_1..x_N,
/// u_0..u_N-1; C: the dynamics rows [A_k B_k -I], with a row scale e per state) by the square root of its
/// largest entry and every row likewise, then rescales the objective so that the mean column norm of H is
/// one. The largest entries decide, never a single small one, so rounding-level entries (1e-34 where a
/// product leaves a zero) cannot make a scale absurd, and the result follows a change of units: inputs in kN
/// instead of N give du 1000 times smaller. The scales are rounded to powers of two (scaling then adds no
/// rounding, and small changes of the data, as the scheduling of an LPV model makes, mostly leave them as
/// they are).
///
/// A variable with finite bounds on both sides (at some stage) is scaled by its largest bound magnitude
/// instead, held through the passes: the barrier of both FMPC modes wants boxes of order one (the real-time
/// mode's fixed kappa is then a barrier of known strength), and a bound is the caller's own statement of the
/// variable's size. Bounds of magnitude 1e15 or more count as infinite here.
///
/// Balanced scales are only defined up to a common factor t (dx, du times t, objective scale over t^2): the
/// bound scales fix it, or, when no variable is bounded on both sides, an objective scale of one.
///
/// Stage-invariant scales make the largest entry over the stages the one that counts, so each pass works on
/// the element-wise largest magnitudes over the stages of each matrix, formed once per compute(). The
/// dynamics' row scale e only serves the equilibration: the solver keeps x_{k+1} with coefficient one (the
/// Newton step does not depend on how the equality rows are scaled), so its scaled dynamics are dx^-1 (A dx,
/// B du).
#include <Eigen/Core>

#include "semiactive/solver/ocp_qp.hpp"

namespace semiactive::solver::detail {

class RuizEquilibration {
 public:
  /// Sizes for nx states and nu inputs; the scales start at one.
  RuizEquilibration(Eigen::Index nx, Eigen::Index nu);

  /// The scales the bounds of p fix (power-of-two rounded); true when they differ from those of the last
  /// call, that is when compute() must run again although no matrix changed. No allocation.
  bool update_bound_scales(const OcpQp& p) noexcept;
  /// Scales of problem p from its matrices, with the bound scales of the last update_bound_scales() held
  /// (vectors do not enter). No allocation.
  void compute(const OcpQp& p) noexcept;
  /// No scaling: all scales one.
  void set_identity() noexcept;

  const Eigen::VectorXd& state_scale() const noexcept { return dx_; }  ///< nx, x = dx .* xs
  const Eigen::VectorXd& input_scale() const noexcept { return du_; }  ///< nu, u = du .* us
  double cost_scale() const noexcept { return cost_; }                 ///< scaled objective = cost * f
  int passes() const noexcept { return passes_; }                      ///< passes of the last compute()

  static constexpr int kMaxPasses = 20;
  /// compute() stops when every column and row norm is within this factor of one.
  static constexpr double kBalance = 1.5;

 private:
  void gather(const OcpQp& p) noexcept;
  Eigen::VectorXd dx_, du_, e_;
  Eigen::VectorXd bound_x_, bound_u_, bound_x_next_, bound_u_next_;  // scales fixed by bounds, 0: free
  double cost_ = 1.0;
  int passes_ = 0;
  // Element-wise largest magnitudes over the stages that enter the KKT matrix.
  Eigen::MatrixXd absQ_, absS_, absR_, absA_, absB_;
  Eigen::VectorXd col_x_, col_u_, row_, hess_x_, hess_u_;
};

}  // namespace semiactive::solver::detail
