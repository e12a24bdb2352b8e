#pragma once
/// Sizes of a linear-quadratic optimal-control QP (the solver's "dim" object).
#include <Eigen/Core>

namespace semiactive::solver {

/// Horizon and stage sizes; fixed when a solver or a problem is set up.
struct QpDimensions {
  Eigen::Index N = 10;  ///< horizon (number of control stages), N >= 1
  Eigen::Index nx = 1;  ///< state size, nx >= 1
  Eigen::Index nu = 1;  ///< input size, nu >= 1

  /// True when N, nx, nu are all >= 1.
  bool valid() const noexcept { return N >= 1 && nx >= 1 && nu >= 1; }
  friend bool operator==(const QpDimensions&, const QpDimensions&) = default;
};

}  // namespace semiactive::solver
