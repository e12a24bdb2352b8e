#pragma once
/// The stage-wise linear MPC problem (HPIPM's OCP QP form):
///
///   minimise  sum_{k=0}^{N-1} ( 1/2 x_k'Q_k x_k + u_k'S_k x_k + 1/2 u_k'R_k u_k + q_k'x_k + r_k'u_k )
///             + 1/2 x_N'Q_N x_N + q_N'x_N
///   subject to x_{k+1} = A_k x_k + B_k u_k + b_k,   x_0 given,
///              lbu_k <= u_k <= ubu_k  (k = 0..N-1),   lbx_k <= x_k <= ubx_k  (k = 1..N),
///              lg_k <= C_k x_k + D_k u_k <= ug_k  (k = 0..N-1, ng rows),  lg_N <= C_N x_N <= ug_N
///              (ng_terminal).
///
/// General rows bound a combination of states and inputs (a suspension travel is a row of x, a damper
/// force a row of [x; u]); either side may be infinite (a row infinite on both sides constrains nothing).
///
/// Updating data in place (the real-time use): an OcpQp holds every per-stage matrix already sized
/// for its QpDimensions. A controller builds one OcpQp at set-up and, each sampling period,
/// overwrites only what changed (`qp.x0 = x_hat; qp.B[k].col(j) *= s;` or `qp.B[k] = B_lpv;`),
/// then calls FmpcSolver::solve(qp, warm). Assigning an expression of the same size never
/// allocates; resizing a member is a caller error reported by the solver as invalid_dimensions.
/// The solver never keeps a reference to the problem and never modifies it.
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "semiactive/solver/qp_dimensions.hpp"

namespace semiactive::solver {

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

struct OcpQpSolution;

/// Problem data. Vectors of stage data are indexed by stage k; sizes are given beside each member.
/// Units are the caller's: the solver scales inputs, states and the objective internally.
struct OcpQp {
  /// All matrices zero, all bounds infinite, x0 = 0.
  explicit OcpQp(const QpDimensions& dims);

  QpDimensions dims;
  Eigen::VectorXd x0;                     ///< nx, initial state (fixed)
  std::vector<Eigen::MatrixXd> A;         ///< N of nx x nx
  std::vector<Eigen::MatrixXd> B;         ///< N of nx x nu
  std::vector<Eigen::VectorXd> b;         ///< N of nx
  std::vector<Eigen::MatrixXd> Q;         ///< N+1 of nx x nx (Q[N] terminal), symmetric PSD
  std::vector<Eigen::MatrixXd> S;         ///< N of nu x nx (cross term u'Sx)
  std::vector<Eigen::MatrixXd> R;         ///< N of nu x nu, symmetric positive definite
  std::vector<Eigen::VectorXd> q;         ///< N+1 of nx (q[N] terminal)
  std::vector<Eigen::VectorXd> r;         ///< N of nu
  std::vector<Eigen::VectorXd> lbu, ubu;  ///< N of nu, -inf / +inf when unbounded
  std::vector<Eigen::VectorXd> lbx, ubx;  ///< N+1 of nx; entry 0 (bounds on x_0) is ignored
  std::vector<Eigen::MatrixXd> C;         ///< N+1 of rows(k) x nx (general rows; C[N] terminal)
  std::vector<Eigen::MatrixXd> D;         ///< N of ng x nu
  std::vector<Eigen::VectorXd> lg, ug;    ///< N+1 of rows(k), -inf / +inf when unbounded

  /// True when every member has the sizes implied by dims.
  bool has_consistent_sizes() const noexcept;
};

/// Objective of the problem at (x, u) of a solution, in the caller's units.
double objective(const OcpQp& problem, const OcpQpSolution& solution) noexcept;
/// max over all finite bounds (box and general rows) of the amount by which the solution violates them (0
/// when feasible).
double max_bound_violation(const OcpQp& problem, const OcpQpSolution& solution) noexcept;
/// max_k || A_k x_k + B_k u_k + b_k - x_{k+1} ||_inf, and || x_0 - problem.x0 ||_inf.
double max_dynamics_residual(const OcpQp& problem, const OcpQpSolution& solution) noexcept;

}  // namespace semiactive::solver
