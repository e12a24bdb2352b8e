#pragma once
/// Test support for the Newton-step solvers of src/solver: random stage-wise LQ problems and their dense
/// KKT solution, the independent reference.
#include <cmath>
#include <random>

#include <Eigen/Dense>

#include "random_ocp_qp.hpp"
#include "riccati_recursion.hpp"

namespace semiactive::solver::detail::testing {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;

struct Lq {
  Matrices A, B, Q, S, R;
  Vectors sx, su, gx, gu, e;
};

/// With spread, the barrier Hessians are as an interior point's near its solution: the state ones zero or
/// 1e-2 to 1e6, the input ones 1e-3 to 1e7 (reduced Hessians with condition numbers up to 1e10).
inline Lq random_lq(Index N, Index nx, Index nu, unsigned seed, bool spread = false) {
  std::mt19937 g(seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  Lq p;
  const auto n = static_cast<std::size_t>(N);
  for (std::size_t k = 0; k <= n; ++k) {
    const MatrixXd L = solver::testing::random_matrix(g, nx + nu, nx + nu);
    MatrixXd H = L * L.transpose() / static_cast<double>(nx + nu);
    H.diagonal().head(nu).array() += 0.1;
    p.Q.push_back(H.bottomRightCorner(nx, nx));
    p.sx.push_back(VectorXd::NullaryExpr(
        nx, [&] { return spread ? (uni(g) < 0.5 ? 0.0 : std::pow(10.0, 8.0 * uni(g) - 2.0)) : uni(g); }));
    p.gx.push_back(solver::testing::random_matrix(g, nx, 1));
    if (k == n) break;
    p.A.push_back(solver::testing::random_matrix(g, nx, nx) / std::sqrt(static_cast<double>(nx)));
    p.B.push_back(solver::testing::random_matrix(g, nx, nu));
    p.S.push_back(H.topRightCorner(nu, nx));
    p.R.push_back(H.topLeftCorner(nu, nu));
    p.su.push_back(
        VectorXd::NullaryExpr(nu, [&] { return spread ? std::pow(10.0, 10.0 * uni(g) - 3.0) : uni(g); }));
    p.gu.push_back(solver::testing::random_matrix(g, nu, 1));
    p.e.push_back(solver::testing::random_matrix(g, nx, 1));
  }
  return p;
}

// Dense KKT of the LQ problem in z = (du_0, dx_1, du_1, ..., dx_N) and the multipliers of the N dynamics.
inline void dense_solve(const Lq& p, Index N, Index nx, Index nu, Vectors& dx, Vectors& du, Vectors& pi) {
  const Index n = N * (nx + nu), m = N * nx;
  auto iu = [&](Index k) { return k * (nx + nu); };
  auto ix = [&](Index k) { return (k - 1) * (nx + nu) + nu; };  // k >= 1
  MatrixXd K = MatrixXd::Zero(n + m, n + m);
  VectorXd rhs = VectorXd::Zero(n + m);
  for (Index k = 0; k < N; ++k) {
    const auto s = static_cast<std::size_t>(k);
    K.block(iu(k), iu(k), nu, nu) = p.R[s];
    K.block(iu(k), iu(k), nu, nu).diagonal() += p.su[s];
    rhs.segment(iu(k), nu) = -p.gu[s];
    if (k >= 1) {
      K.block(ix(k), ix(k), nx, nx) = p.Q[s];
      K.block(ix(k), ix(k), nx, nx).diagonal() += p.sx[s];
      K.block(iu(k), ix(k), nu, nx) = p.S[s];
      K.block(ix(k), iu(k), nx, nu) = p.S[s].transpose();
      rhs.segment(ix(k), nx) = -p.gx[s];
    }
    // dx_{k+1} - A dx_k - B du_k = e_k
    const Index r = n + k * nx;
    K.block(r, ix(k + 1), nx, nx) = MatrixXd::Identity(nx, nx);
    K.block(r, iu(k), nx, nu) = -p.B[s];
    if (k >= 1) K.block(r, ix(k), nx, nx) = -p.A[s];
    rhs.segment(r, nx) = p.e[s];
  }
  const auto sN = static_cast<std::size_t>(N);
  K.block(ix(N), ix(N), nx, nx) = p.Q[sN];
  K.block(ix(N), ix(N), nx, nx).diagonal() += p.sx[sN];
  rhs.segment(ix(N), nx) = -p.gx[sN];
  MatrixXd Ksym = K;
  Ksym.bottomLeftCorner(m, n) = K.bottomLeftCorner(m, n);
  Ksym.topRightCorner(n, m) = K.bottomLeftCorner(m, n).transpose();
  const VectorXd z = Ksym.fullPivLu().solve(rhs);
  dx.assign(sN + 1, VectorXd::Zero(nx));
  du.assign(sN, VectorXd::Zero(nu));
  pi.assign(sN, VectorXd::Zero(nx));
  for (Index k = 0; k < N; ++k) {
    const auto s = static_cast<std::size_t>(k);
    du[s] = z.segment(iu(k), nu);
    dx[s + 1] = z.segment(ix(k + 1), nx);
    // Lagrangian with + pi'(dx_{k+1} - A dx_k - B du_k - e_k): the LQ multipliers are -that.
    pi[s] = -z.segment(n + k * nx, nx);
  }
}

inline double max_abs_diff(const Vectors& a, const Vectors& b) {
  double d = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) d = std::max(d, (a[k] - b[k]).lpNorm<Eigen::Infinity>());
  return d;
}
inline double max_abs(const Vectors& a) {
  double d = 1.0;
  for (const auto& v : a) d = std::max(d, v.lpNorm<Eigen::Infinity>());
  return d;
}

}  // namespace semiactive::solver::detail::testing
