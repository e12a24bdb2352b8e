#pragma once
/// Sizes of a linear-quadratic optimal-control QP (the solver's "dim" object).
#include <Eigen/Core>

namespace semiactive::solver {

/// Horizon and stage sizes; fixed when a solver or a problem is set up.
struct QpDimensions {
  Eigen::Index N = 10;  ///< horizon (number of control stages), N >= 1
  Eigen::Index nx = 1;  ///< state size, nx >= 1
  Eigen::Index nu = 1;  ///< input size, nu >= 1
  /// General constraint rows of each stage k = 0..N-1 (lg <= C x_k + D u_k <= ug), >= 0.
  Eigen::Index ng = 0;
  /// General constraint rows of the terminal stage (lg <= C x_N <= ug), >= 0.
  Eigen::Index ng_terminal = 0;

  /// Rows of stage k (0..N): ng, or ng_terminal for k = N.
  Eigen::Index rows(Eigen::Index k) const noexcept { return k < N ? ng : ng_terminal; }
  /// True when N, nx, nu are all >= 1 and ng, ng_terminal >= 0.
  bool valid() const noexcept { return N >= 1 && nx >= 1 && nu >= 1 && ng >= 0 && ng_terminal >= 0; }
  friend bool operator==(const QpDimensions&, const QpDimensions&) = default;
};

}  // namespace semiactive::solver
