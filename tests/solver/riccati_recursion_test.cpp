// The Riccati recursion on padded blocks against a dense KKT solve of the same LQ problem, for sizes that
// exercise every kernel path (1 to 9+ packets of rows, column-block remainders, several row chunks).
#include "riccati_recursion.hpp"

#include <random>

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include "padded_stage_data.hpp"
#include "random_ocp_qp.hpp"

namespace semiactive::solver::detail {
namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;

struct Lq {
  Matrices A, B, Q, S, R;
  Vectors sx, su, gx, gu, e;
};

Lq random_lq(Index N, Index nx, Index nu, unsigned seed) {
  std::mt19937 g(seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  Lq p;
  const auto n = static_cast<std::size_t>(N);
  for (std::size_t k = 0; k <= n; ++k) {
    const MatrixXd L = testing::random_matrix(g, nx + nu, nx + nu);
    MatrixXd H = L * L.transpose() / static_cast<double>(nx + nu);
    H.diagonal().head(nu).array() += 0.1;
    p.Q.push_back(H.bottomRightCorner(nx, nx));
    p.sx.push_back(VectorXd::NullaryExpr(nx, [&] { return uni(g); }));
    p.gx.push_back(testing::random_matrix(g, nx, 1));
    if (k == n) break;
    p.A.push_back(testing::random_matrix(g, nx, nx) / std::sqrt(static_cast<double>(nx)));
    p.B.push_back(testing::random_matrix(g, nx, nu));
    p.S.push_back(H.topRightCorner(nu, nx));
    p.R.push_back(H.topLeftCorner(nu, nu));
    p.su.push_back(VectorXd::NullaryExpr(nu, [&] { return uni(g); }));
    p.gu.push_back(testing::random_matrix(g, nu, 1));
    p.e.push_back(testing::random_matrix(g, nx, 1));
  }
  return p;
}

// Dense KKT of the LQ problem in z = (du_0, dx_1, du_1, ..., dx_N) and the multipliers of the N dynamics.
void dense_solve(const Lq& p, Index N, Index nx, Index nu, Vectors& dx, Vectors& du, Vectors& pi) {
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

double max_abs_diff(const Vectors& a, const Vectors& b) {
  double d = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) d = std::max(d, (a[k] - b[k]).lpNorm<Eigen::Infinity>());
  return d;
}
double max_abs(const Vectors& a) {
  double d = 1.0;
  for (const auto& v : a) d = std::max(d, v.lpNorm<Eigen::Infinity>());
  return d;
}

TEST(RiccatiRecursion, AgreesWithDenseKktSolveForAllKernelSizes) {
  unsigned seed = 1;
  for (Index nx : {1, 2, 3, 4, 5, 7, 8, 13, 14, 18, 21, 33, 40}) {
    for (Index nu : {1, 2, 3, 4, 6, 9}) {
      const Index N = 1 + static_cast<Index>(seed % 4);
      const Lq p = random_lq(N, nx, nu, seed++);
      PaddedStageData d(N, nx, nu);
      d.load(p.A, p.B, p.Q, p.S, p.R);
      RiccatiRecursion riccati(N, nx, nu);
      ASSERT_TRUE(riccati.factor(d, p.sx, p.su));
      Vectors dx(static_cast<std::size_t>(N) + 1, VectorXd::Zero(nx)),
          du(static_cast<std::size_t>(N), VectorXd::Zero(nu)),
          pi(static_cast<std::size_t>(N), VectorXd::Zero(nx));
      riccati.solve(d, p.gx, p.gu, p.e, dx, du, pi);
      Vectors rdx, rdu, rpi;
      dense_solve(p, N, nx, nu, rdx, rdu, rpi);
      const double tol = 1e-9;
      EXPECT_LT(max_abs_diff(dx, rdx) / max_abs(rdx), tol) << "nx " << nx << " nu " << nu;
      EXPECT_LT(max_abs_diff(du, rdu) / max_abs(rdu), tol) << "nx " << nx << " nu " << nu;
      EXPECT_LT(max_abs_diff(pi, rpi) / max_abs(rpi), tol) << "nx " << nx << " nu " << nu;
    }
  }
}

TEST(RiccatiRecursion, RegularisedStepSolvesTheShiftedProblem) {
  // The solver predicts the residual along a step from the step's own equations, so what the regularisation
  // changes must be exactly R_k + input_shift(k) I.
  const Index N = 4, nx = 7, nu = 3;
  Lq p = random_lq(N, nx, nu, 11);
  PaddedStageData d(N, nx, nu);
  d.load(p.A, p.B, p.Q, p.S, p.R);
  RiccatiRecursion riccati(N, nx, nu);
  ASSERT_TRUE(riccati.factor(d, p.sx, p.su));
  for (Index k = 0; k < N; ++k) EXPECT_EQ(riccati.input_shift(k), 0.0);
  ASSERT_TRUE(riccati.factor(d, p.sx, p.su, 1e-3));
  Vectors dx(N + 1, VectorXd::Zero(nx)), du(N, VectorXd::Zero(nu)), pi(N, VectorXd::Zero(nx));
  riccati.solve(d, p.gx, p.gu, p.e, dx, du, pi);
  Lq shifted = p;
  for (Index k = 0; k < N; ++k) {
    EXPECT_GT(riccati.input_shift(k), 1e-3);
    shifted.su[static_cast<std::size_t>(k)].array() += riccati.input_shift(k);
  }
  Vectors rdx, rdu, rpi;
  dense_solve(shifted, N, nx, nu, rdx, rdu, rpi);
  EXPECT_LT(max_abs_diff(dx, rdx) / max_abs(rdx), 1e-9);
  EXPECT_LT(max_abs_diff(du, rdu) / max_abs(rdu), 1e-9);
  EXPECT_LT(max_abs_diff(pi, rpi) / max_abs(rpi), 1e-9);
}

TEST(RiccatiRecursion, ReportsIndefiniteReducedHessian) {
  const Index N = 3, nx = 5, nu = 2;
  Lq p = random_lq(N, nx, nu, 7);
  p.R[1] = -10.0 * MatrixXd::Identity(nu, nu);
  p.su[1].setZero();
  PaddedStageData d(N, nx, nu);
  d.load(p.A, p.B, p.Q, p.S, p.R);
  RiccatiRecursion riccati(N, nx, nu);
  EXPECT_FALSE(riccati.factor(d, p.sx, p.su));
}

}  // namespace
}  // namespace semiactive::solver::detail
