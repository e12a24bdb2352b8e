// The Riccati recursion on padded blocks against a dense KKT solve of the same LQ problem, for sizes that
// exercise every kernel path (1 to 9+ packets of rows, column-block remainders, several row chunks).
#include "riccati_recursion.hpp"

#include <random>

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include "dense_lq.hpp"
#include "padded_stage_data.hpp"

namespace semiactive::solver::detail {
namespace {

using namespace testing;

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

TEST(RiccatiRecursion, AgreesWithDenseKktSolveForIllConditionedBarrierHessians) {
  // The barrier Hessians of an interior point near its solution span many orders of magnitude: the step must
  // stay as accurate as the dense solve (substitutions with the Cholesky factor, never an explicit inverse).
  unsigned seed = 100;
  for (Index nx : {1, 3, 6, 14, 18})
    for (Index nu : {1, 2, 4, 6, 8, 9}) {
      const Index N = 2 + static_cast<Index>(seed % 5);
      const Lq p = random_lq(N, nx, nu, seed++, true);
      PaddedStageData d(N, nx, nu);
      d.load(p.A, p.B, p.Q, p.S, p.R);
      RiccatiRecursion riccati(N, nx, nu);
      ASSERT_TRUE(riccati.factor(d, p.sx, p.su));
      Vectors dx(N + 1, VectorXd::Zero(nx)), du(N, VectorXd::Zero(nu)), pi(N, VectorXd::Zero(nx));
      riccati.solve(d, p.gx, p.gu, p.e, dx, du, pi);
      Vectors rdx, rdu, rpi;
      dense_solve(p, N, nx, nu, rdx, rdu, rpi);
      EXPECT_LT(max_abs_diff(dx, rdx) / max_abs(rdx), 1e-9) << "nx " << nx << " nu " << nu;
      EXPECT_LT(max_abs_diff(du, rdu) / max_abs(rdu), 1e-9) << "nx " << nx << " nu " << nu;
      EXPECT_LT(max_abs_diff(pi, rpi) / max_abs(rpi), 1e-9) << "nx " << nx << " nu " << nu;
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
