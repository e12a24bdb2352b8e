// The Newton step by partial condensing against the dense KKT solve of the same LQ problem: every stage's
// dx, du and pi, for even and odd N (a last single stage), barrier Hessians on the kept states, badly
// conditioned input Hessians, and the regularised step.
#include "paired_riccati.hpp"

#include <gtest/gtest.h>

#include "dense_lq.hpp"
#include "padded_stage_data.hpp"

namespace semiactive::solver::detail {
namespace {

using namespace testing;

/// Zero barrier Hessian on the states the pairing eliminates (the condition under which it applies).
void clear_eliminated(Lq& p, Index N) {
  for (Index k = 1; k < N; ++k)
    if (PairedRiccati::eliminated(k, N)) p.sx[static_cast<std::size_t>(k)].setZero();
}

struct Step {
  Vectors dx, du, pi;
  Step(Index N, Index nx, Index nu)
      : dx(N + 1, VectorXd::Zero(nx)), du(N, VectorXd::Zero(nu)), pi(N, VectorXd::Zero(nx)) {}
};

/// The paired Newton step of p (stage data loaded, paired, factorised with the given regularisation).
struct CondensedStep {
  PaddedStageData d;
  PairedRiccati paired;
  Step s;
  bool factored;
  CondensedStep(const Lq& p, Index N, Index nx, Index nu, double regularisation = 0.0)
      : d(N, nx, nu), paired(N, nx, nu), s(N, nx, nu) {
    d.load(p.A, p.B, p.Q, p.S, p.R);
    paired.pair_stages(d);
    factored = paired.factor(p.sx, p.su, regularisation);
    if (factored) paired.solve(d, p.gx, p.gu, p.e, s.dx, s.du, s.pi);
  }
};

void expect_agrees_with_dense(const Lq& p, const Step& s, Index N, Index nx, Index nu, double tol) {
  Vectors rdx, rdu, rpi;
  dense_solve(p, N, nx, nu, rdx, rdu, rpi);
  EXPECT_LT(max_abs_diff(s.dx, rdx) / max_abs(rdx), tol) << "N " << N << " nx " << nx << " nu " << nu;
  EXPECT_LT(max_abs_diff(s.du, rdu) / max_abs(rdu), tol) << "N " << N << " nx " << nx << " nu " << nu;
  EXPECT_LT(max_abs_diff(s.pi, rpi) / max_abs(rpi), tol) << "N " << N << " nx " << nx << " nu " << nu;
}

TEST(PairedRiccati, AgreesWithDenseKktSolveForEvenAndOddHorizons) {
  unsigned seed = 1;
  for (bool spread : {false, true})
    for (Index N : {1, 2, 3, 4, 7, 10})
      for (Index nx : {3, 8, 14, 18})
        for (Index nu : {1, 2, 4}) {
          Lq p = random_lq(N, nx, nu, seed++, spread);
          clear_eliminated(p, N);
          const CondensedStep c(p, N, nx, nu);
          ASSERT_TRUE(c.factored);
          expect_agrees_with_dense(p, c.s, N, nx, nu, 1e-9);
        }
}

TEST(PairedRiccati, RegularisedStepSolvesTheShiftedProblem) {
  // As for the stage-wise recursion: the regularisation must change exactly R_k + input_shift(k) I.
  const Index N = 5, nx = 9, nu = 2;
  Lq p = random_lq(N, nx, nu, 21);
  clear_eliminated(p, N);
  const CondensedStep exact(p, N, nx, nu);
  ASSERT_TRUE(exact.factored);
  for (Index k = 0; k < N; ++k) EXPECT_EQ(exact.paired.input_shift(k), 0.0);
  const CondensedStep c(p, N, nx, nu, 1e-3);
  ASSERT_TRUE(c.factored);
  Lq shifted = p;
  for (Index k = 0; k < N; ++k) {
    EXPECT_GT(c.paired.input_shift(k), 1e-3);
    shifted.su[static_cast<std::size_t>(k)].array() += c.paired.input_shift(k);
  }
  expect_agrees_with_dense(shifted, c.s, N, nx, nu, 1e-9);
}

TEST(PairedRiccati, FollowsTheStageDataWhenPairedAgain) {
  const Index N = 6, nx = 10, nu = 3;
  Lq p = random_lq(N, nx, nu, 5);
  clear_eliminated(p, N);
  PaddedStageData d(N, nx, nu);
  d.load(p.A, p.B, p.Q, p.S, p.R);
  PairedRiccati paired(N, nx, nu);
  paired.pair_stages(d);
  Lq q = random_lq(N, nx, nu, 6);  // new stage data, same barrier Hessians and right-hand sides
  q.sx = p.sx;
  q.su = p.su;
  q.gx = p.gx;
  q.gu = p.gu;
  q.e = p.e;
  d.load(q.A, q.B, q.Q, q.S, q.R);
  paired.pair_stages(d);
  ASSERT_TRUE(paired.factor(q.sx, q.su));
  Step s(N, nx, nu);
  paired.solve(d, q.gx, q.gu, q.e, s.dx, s.du, s.pi);
  expect_agrees_with_dense(q, s, N, nx, nu, 1e-9);
}

TEST(PairedRiccati, PaysOffWhenInputsAreFewAgainstStates) {
  EXPECT_TRUE(PairedRiccati::pays_off(14, 4));
  EXPECT_TRUE(PairedRiccati::pays_off(18, 4));
  EXPECT_FALSE(PairedRiccati::pays_off(2, 6));
  EXPECT_FALSE(PairedRiccati::pays_off(4, 4));
}

TEST(PairedRiccati, ReportsIndefiniteReducedHessian) {
  const Index N = 4, nx = 5, nu = 2;
  Lq p = random_lq(N, nx, nu, 7);
  clear_eliminated(p, N);
  p.R[3] = -10.0 * MatrixXd::Identity(nu, nu);
  p.su[3].setZero();
  EXPECT_FALSE(CondensedStep(p, N, nx, nu).factored);
}

}  // namespace
}  // namespace semiactive::solver::detail
