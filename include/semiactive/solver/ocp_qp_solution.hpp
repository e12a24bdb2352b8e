#pragma once
/// Primal and dual trajectories of an OcpQp; also the warm start handed to the solver.
#include <vector>

#include <Eigen/Core>

#include "semiactive/solver/qp_dimensions.hpp"

namespace semiactive::solver {

/// Sign conventions (Lagrangian of the problem in the caller's units):
///   L = f + sum_k pi_k'(A_k x_k + B_k u_k + b_k - x_{k+1})
///         + sum lam_lbu'(lbu - u) + lam_ubu'(u - ubu) + (same for x)
///         + sum lam_lg'(lg - C x - D u) + lam_ug'(C x + D u - ug),  all lam >= 0.
struct OcpQpSolution {
  /// Zero trajectories of the sizes of dims, has_duals = false.
  explicit OcpQpSolution(const QpDimensions& dims);

  std::vector<Eigen::VectorXd> x;                 ///< N+1 of nx
  std::vector<Eigen::VectorXd> u;                 ///< N of nu
  std::vector<Eigen::VectorXd> pi;                ///< N of nx, multipliers of the dynamics
  std::vector<Eigen::VectorXd> lam_lbu, lam_ubu;  ///< N of nu (0 where the bound is infinite)
  std::vector<Eigen::VectorXd> lam_lbx, lam_ubx;  ///< N+1 of nx (entry 0 unused, 0)
  std::vector<Eigen::VectorXd> lam_lg, lam_ug;    ///< N+1 of rows(k), general rows (0 where infinite)
  /// When used as a warm start: true if pi and lam are meaningful (the solver fills them and sets it).
  bool has_duals = false;

  /// Shift by one stage in place, for the next sampling period (no allocation):
  /// u_k <- u_{k+1}, x_k <- x_{k+1}, duals likewise; the last stage is repeated (the general-row multipliers
  /// of stage N-1 are kept: the terminal rows are others).
  void shift() noexcept;
  /// True when all members have the sizes implied by dims.
  bool has_sizes(const QpDimensions& dims) const noexcept;
};

}  // namespace semiactive::solver
