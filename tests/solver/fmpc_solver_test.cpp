#include "semiactive/solver/fmpc_solver.hpp"

#include <cmath>
#include <limits>
#include <random>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "ipopt_reference.hpp"
#include "kkt_check.hpp"
#include "random_ocp_qp.hpp"

namespace semiactive::solver {
namespace {

using testing::kkt_residuals;
using testing::random_ocp_qp;
using testing::solve_with_ipopt;

double relative(double a, double b) {
  return std::abs(a - b) / std::max(1.0, std::abs(b));
}

double max_relative_difference(const OcpQpSolution& a, const OcpQpSolution& b) {
  double scale = 1.0, diff = 0.0;
  for (std::size_t k = 0; k < a.u.size(); ++k) {
    scale = std::max({scale, b.u[k].lpNorm<Eigen::Infinity>(), b.x[k + 1].lpNorm<Eigen::Infinity>()});
    diff = std::max({diff, (a.u[k] - b.u[k]).lpNorm<Eigen::Infinity>(),
                     (a.x[k + 1] - b.x[k + 1]).lpNorm<Eigen::Infinity>()});
  }
  return diff / scale;
}

struct Case {
  Eigen::Index N, nx, nu;
  bool ubounds, xbounds;
};

const Case kCases[] = {{1, 1, 1, true, true},     {1, 3, 2, true, false},   {2, 4, 1, false, true},
                       {5, 6, 2, true, true},     {10, 14, 4, true, false}, {10, 18, 4, true, true},
                       {20, 8, 3, true, true},    {30, 20, 6, true, true},  {50, 5, 2, true, true},
                       {50, 12, 6, false, false}, {7, 2, 6, true, true},    {15, 10, 1, true, true}};

TEST(FmpcSolver, AccurateModeMatchesIpoptOnRandomProblems) {
  unsigned seed = 1;
  for (const Case& c : kCases) {
    const QpDimensions d{c.N, c.nx, c.nu};
    testing::RandomQpOptions o;
    o.input_bounds = c.ubounds;
    o.state_bounds = c.xbounds;
    const OcpQp qp = random_ocp_qp(d, seed++, o);
    const auto ref = solve_with_ipopt(qp);
    ASSERT_TRUE(ref.success) << "IPOPT failed, N=" << c.N << " nx=" << c.nx;
    FmpcSolver solver(d, FmpcSettings::accurate(1e-9));
    const FmpcInfo info = solver.solve(qp);
    ASSERT_EQ(info.status, SolverStatus::solved) << "N=" << c.N << " nx=" << c.nx << " nu=" << c.nu << " "
                                                 << to_string(info.status) << " " << info.detail;
    EXPECT_LT(relative(info.objective, ref.objective), 1e-6) << info.objective << " vs " << ref.objective;
    // Objectives agree to 1e-6; minimisers only to ~1e-4 on these random problems (ill-conditioned reduced
    // Hessians, degenerate active sets). FMPC's own accuracy is checked by the KKT test.
    EXPECT_LT(max_relative_difference(solver.solution(), ref.solution), 1e-3)
        << "N=" << c.N << " nx=" << c.nx;
    EXPECT_LT(info.iterations, 40);
  }
}

TEST(FmpcSolver, AccurateModeSatisfiesKktConditions) {
  unsigned seed = 100;
  for (const Case& c : kCases) {
    const QpDimensions d{c.N, c.nx, c.nu};
    testing::RandomQpOptions o;
    o.input_bounds = c.ubounds;
    o.state_bounds = c.xbounds;
    const OcpQp qp = random_ocp_qp(d, seed++, o);
    FmpcSolver solver(d, FmpcSettings::accurate(1e-9));
    const FmpcInfo info = solver.solve(qp);
    ASSERT_EQ(info.status, SolverStatus::solved);
    const auto kkt = kkt_residuals(qp, solver.solution());
    EXPECT_LT(kkt.stationarity, 1e-7);
    EXPECT_LT(kkt.primal, 1e-7);
    EXPECT_LT(kkt.complementarity / (1.0 + std::abs(info.objective)), 1e-8);
    EXPECT_LT(kkt.dual_sign, 1e-12);
    EXPECT_EQ(info.max_bound_violation, 0.0);
  }
}

TEST(FmpcSolver, BadlyScaledProblemMatchesIpopt) {
  for (Eigen::Index nx : {14, 18}) {
    const QpDimensions d{10, nx, 4};
    const OcpQp qp = testing::suspension_like_qp(d, 7);
    const auto ref = solve_with_ipopt(qp);
    ASSERT_TRUE(ref.success);
    FmpcSolver solver(d, FmpcSettings::accurate(1e-12));
    const FmpcInfo info = solver.solve(qp);
    ASSERT_EQ(info.status, SolverStatus::solved);
    EXPECT_LT(relative(info.objective, ref.objective), 1e-6) << info.objective << " vs " << ref.objective;
    EXPECT_LT(max_relative_difference(solver.solution(), ref.solution), 1e-6);
  }
}

TEST(FmpcSolver, RoundingLevelEntriesAndInputUnitsDoNotChangeTheAnswer) {
  // As another tool writes the problem: rank-2 output weights with rounding-level entries (1e-34 of the
  // largest) where zeros would be, inputs in units of 1e-4 and 1e3 of the original ones. Every variant has
  // the optimum IPOPT finds, and the real-time mode (warm started) stays within its barrier gap of it.
  Eigen::VectorXd unit(4);
  unit << 1e-4, 1e3, 1.0, 1e-4;
  for (Eigen::Index nx : {14, 18}) {
    const QpDimensions d{10, nx, 4};
    const OcpQp base = testing::output_weighted_qp(d, 3);
    for (const OcpQp& qp : {base, testing::in_input_units(base, unit)}) {
      const auto ref = solve_with_ipopt(qp);
      ASSERT_TRUE(ref.success);
      FmpcSolver accurate(d, FmpcSettings::accurate());
      const FmpcInfo info = accurate.solve(qp);
      EXPECT_EQ(info.status, SolverStatus::solved) << "nx=" << nx << " " << to_string(info.status);
      EXPECT_LT(relative(info.objective, ref.objective), 1e-6) << info.objective << " vs " << ref.objective;
      EXPECT_LT(info.duality_gap, 1e-6 * std::max(1.0, std::abs(ref.objective)));
      // Real time as in closed loop: warm started, five Newton steps.
      FmpcSolver rt(d, FmpcSettings::real_time());
      rt.solve(qp, accurate.solution());
      const OcpQpSolution warm = rt.solution();
      const FmpcInfo rti = rt.solve(qp, warm);
      EXPECT_EQ(rti.status, SolverStatus::approximate);
      EXPECT_EQ(rti.max_bound_violation, 0.0);
      EXPECT_LE(rti.objective - ref.objective, 2.0 * rti.duality_gap + 1e-6 * std::abs(ref.objective));
      EXPECT_LT(rti.duality_gap, 0.05 * std::abs(ref.objective)) << "nx=" << nx;
    }
  }
}

TEST(FmpcSolver, UnconstrainedProblemTakesOneNewtonStep) {
  const QpDimensions d{12, 6, 2};
  testing::RandomQpOptions o;
  o.input_bounds = o.state_bounds = false;
  const OcpQp qp = random_ocp_qp(d, 5, o);
  FmpcSolver solver(d, FmpcSettings::real_time());
  const FmpcInfo info = solver.solve(qp);
  EXPECT_EQ(info.status, SolverStatus::solved);
  EXPECT_LE(info.iterations, 2);
  const auto ref = solve_with_ipopt(qp);
  EXPECT_LT(relative(info.objective, ref.objective), 1e-9);
  const auto kkt = kkt_residuals(qp, solver.solution());
  EXPECT_LT(kkt.stationarity, 1e-9);
  EXPECT_LT(kkt.primal, 1e-9);
}

TEST(FmpcSolver, RealTimeObjectiveWithinBarrierGap) {
  // Converged barrier solution: 0 <= f - f* <= m kappa (in the caller's units, info.duality_gap).
  unsigned seed = 200;
  for (const Case& c : kCases) {
    const QpDimensions d{c.N, c.nx, c.nu};
    const OcpQp qp = random_ocp_qp(d, seed++);
    FmpcSolver accurate(d, FmpcSettings::accurate());
    ASSERT_EQ(accurate.solve(qp).status, SolverStatus::solved);
    const double fstar = objective(qp, accurate.solution());
    FmpcSolver rt(d, FmpcSettings::real_time(1e-2, 100));
    const FmpcInfo info = rt.solve(qp);
    ASSERT_EQ(info.status, SolverStatus::approximate) << "N=" << c.N << " nx=" << c.nx;
    EXPECT_EQ(info.max_bound_violation, 0.0);
    EXPECT_LT(info.primal_residual, 1e-7);
    EXPECT_GE(info.objective - fstar, -1e-9 * std::max(1.0, std::abs(fstar)));
    EXPECT_LE(info.objective - fstar, info.duality_gap * (1 + 1e-6));
  }
}

TEST(FmpcSolver, RealTimePredictedResidualsMatchEvaluatedOnes) {
  // The line search predicts the residual along each step instead of evaluating it (element-wise barrier
  // terms for the bounded entries, here on states and inputs); convergence is only reported on an evaluated
  // residual, and the reported residuals are evaluated ones.
  unsigned seed = 300;
  for (const Case& c : kCases) {
    const QpDimensions d{c.N, c.nx, c.nu};
    testing::RandomQpOptions o;
    o.input_bounds = true;
    o.state_bounds = true;
    const OcpQp qp = random_ocp_qp(d, seed++, o);
    FmpcSolver rt(d, FmpcSettings::real_time(1e-2, 100));
    const FmpcInfo info = rt.solve(qp);
    ASSERT_EQ(info.status, SolverStatus::approximate) << "N=" << c.N << " nx=" << c.nx;
    EXPECT_LE(info.iterations, 99);  // stopped on the barrier residual, not the step budget
    EXPECT_LE(info.relative_dual_residual, 1e-8);
    EXPECT_LT(info.primal_residual, 1e-7);
    EXPECT_EQ(info.max_bound_violation, 0.0);
  }
}

TEST(FmpcSolver, RealTimeModeWithFiveStepsIsCloseOnBadlyScaledProblem) {
  const QpDimensions d{10, 14, 4};
  const OcpQp qp = testing::suspension_like_qp(d, 3);
  FmpcSolver accurate(d, FmpcSettings::accurate());
  ASSERT_EQ(accurate.solve(qp).status, SolverStatus::solved);
  const double fstar = objective(qp, accurate.solution());
  FmpcSolver rt(d, FmpcSettings::real_time());
  rt.solve(qp, accurate.solution());  // warm start as in closed loop
  OcpQpSolution warm = rt.solution();
  const FmpcInfo info = rt.solve(qp, warm);
  EXPECT_TRUE(has_solution(info.status));
  EXPECT_LE(info.iterations, 5);
  EXPECT_EQ(info.max_bound_violation, 0.0);
  EXPECT_LE(info.objective - fstar, 2.0 * info.duality_gap + 1e-6 * std::abs(fstar));
}

TEST(FmpcSolver, WarmStartFromExactSolutionConvergesInOneOrTwoSteps) {
  const QpDimensions d{10, 8, 3};
  const OcpQp qp = random_ocp_qp(d, 42);
  FmpcSettings rts = FmpcSettings::real_time(1e-2, 100);
  FmpcSolver rt(d, rts);
  ASSERT_EQ(rt.solve(qp).status, SolverStatus::approximate);
  const OcpQpSolution exact_rt = rt.solution();
  const FmpcInfo again = rt.solve(qp, exact_rt);
  EXPECT_EQ(again.status, SolverStatus::approximate);
  EXPECT_LE(again.iterations, 2);

  FmpcSettings as = FmpcSettings::accurate();
  as.interior_margin = 1e-9;
  FmpcSolver acc(d, as);
  ASSERT_EQ(acc.solve(qp).status, SolverStatus::solved);
  const OcpQpSolution exact = acc.solution();
  const FmpcInfo warm = acc.solve(qp, exact);
  EXPECT_EQ(warm.status, SolverStatus::solved);
  EXPECT_LE(warm.iterations, 2);
}

TEST(FmpcSolver, ShiftedWarmStartNeedsFewerIterations) {
  const QpDimensions d{10, 14, 4};
  OcpQp qp = testing::suspension_like_qp(d, 11);
  FmpcSolver solver(d, FmpcSettings::accurate());
  const FmpcInfo cold = solver.solve(qp);
  ASSERT_EQ(cold.status, SolverStatus::solved);
  OcpQpSolution warm = solver.solution();
  qp.x0 = warm.x[1];
  warm.shift();
  const FmpcInfo next = solver.solve(qp, warm);
  EXPECT_EQ(next.status, SolverStatus::solved);
  EXPECT_LT(next.iterations, cold.iterations);
}

TEST(FmpcSolver, BadDataIsReportedBeforeAnyWork) {
  const QpDimensions d{4, 3, 2};
  const OcpQp good = random_ocp_qp(d, 9);
  FmpcSolver solver(d);
  {
    OcpQp qp = good;
    qp.A[2](1, 1) = std::numeric_limits<double>::quiet_NaN();
    const FmpcInfo info = solver.solve(qp);
    EXPECT_EQ(info.status, SolverStatus::invalid_data);
    EXPECT_EQ(info.stage, 2);
    EXPECT_EQ(info.iterations, 0);
  }
  {
    OcpQp qp = good;
    qp.q[4][0] = std::numeric_limits<double>::infinity();
    EXPECT_EQ(solver.solve(qp).status, SolverStatus::invalid_data);
  }
  {
    OcpQp qp = good;
    qp.R[1] = -Eigen::MatrixXd::Identity(2, 2);
    const FmpcInfo info = solver.solve(qp);
    EXPECT_EQ(info.status, SolverStatus::non_convex);
    EXPECT_EQ(info.stage, 1);
  }
  {
    OcpQp qp = good;
    qp.Q[2] = -Eigen::MatrixXd::Identity(3, 3);
    EXPECT_EQ(solver.solve(qp).status, SolverStatus::non_convex);
  }
  {
    OcpQp qp = good;
    qp.lbu[3][1] = 1.0;
    qp.ubu[3][1] = 0.5;
    const FmpcInfo info = solver.solve(qp);
    EXPECT_EQ(info.status, SolverStatus::empty_bound_interval);
    EXPECT_EQ(info.stage, 3);
  }
  {
    OcpQp qp = good;
    qp.B[0].resize(3, 3);
    EXPECT_EQ(solver.solve(qp).status, SolverStatus::invalid_dimensions);
  }
  {
    OcpQpSolution warm(d);
    warm.u[1][0] = std::numeric_limits<double>::quiet_NaN();
    EXPECT_EQ(solver.solve(good, warm).status, SolverStatus::invalid_data);
  }
  EXPECT_NO_THROW(validate(good));
  EXPECT_EQ(to_string(SolverStatus::non_convex), "non_convex");
}

TEST(FmpcSolver, RankDeficientPsdStageHessiansAreAcceptedIndefiniteRejected) {
  const QpDimensions d{6, 6, 2};
  OcpQp qp = random_ocp_qp(d, 31);
  std::mt19937 g(5);
  for (std::size_t k = 0; k <= 6; ++k) {
    const Eigen::MatrixXd C = testing::random_matrix(g, 2, 6);  // output weight of rank 2
    qp.Q[k] = 1e4 * C.transpose() * C;
    if (k < 6) qp.S[k].setZero();
  }
  EXPECT_NO_THROW(validate(qp));
  FmpcSolver solver(d, FmpcSettings::accurate());
  EXPECT_EQ(solver.solve(qp).status, SolverStatus::solved);
  const auto ref = solve_with_ipopt(qp);
  ASSERT_TRUE(ref.success);
  EXPECT_LT(relative(solver.solve(qp).objective, ref.objective), 1e-6);
  // A coupling S that makes [Q S'; S R] indefinite although Q and R are PSD.
  qp.S[3] = 10.0 * testing::random_matrix(g, 2, 6);
  const FmpcInfo info = FmpcSolver(d).check(qp);
  EXPECT_EQ(info.status, SolverStatus::non_convex);
  EXPECT_EQ(info.stage, 3);
  try {
    validate(qp);
    ADD_FAILURE() << "validate accepted an indefinite stage Hessian";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::StartsWith("OcpQp: non_convex: "));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("(stage 3)"));
  }
}

TEST(FmpcSolver, ValidateThrowsNamingTheStatusAndTheFault) {
  // validate() is the set-up check (it throws, as validate() does in model, control and road);
  // FmpcSolver::check gives the same verdict as a status in real time.
  OcpQp bad_sizes(QpDimensions{2, 2, 1});
  bad_sizes.dims.nx = 0;
  EXPECT_THAT([&] { validate(bad_sizes); }, ::testing::ThrowsMessage<std::invalid_argument>(
                                                ::testing::StartsWith("OcpQp: invalid_dimensions: ")));
  OcpQp empty_box = random_ocp_qp(QpDimensions{3, 2, 1}, 7);
  empty_box.lbu[1][0] = empty_box.ubu[1][0] = 0.5;
  EXPECT_EQ(FmpcSolver(empty_box.dims).check(empty_box).status, SolverStatus::empty_bound_interval);
  EXPECT_THAT([&] { validate(empty_box); }, ::testing::ThrowsMessage<std::invalid_argument>(::testing::AllOf(
                                                ::testing::StartsWith("OcpQp: empty_bound_interval: "),
                                                ::testing::HasSubstr("(stage 1)"))));
}

TEST(FmpcSolver, ReusedSolverAgreesWithFreshSolverWhenDataChange) {
  // The scaled blocks are cached between solves and recomputed only when their source or the scaling
  // changes: every kind of change must give what a fresh solver gives.
  const QpDimensions d{8, 7, 3};
  OcpQp qp = random_ocp_qp(d, 51);
  FmpcSolver reused(d, FmpcSettings::accurate());
  ASSERT_EQ(reused.solve(qp).status, SolverStatus::solved);
  for (int change = 0; change < 6; ++change) {
    switch (change) {
      case 0:
        qp.A[2](1, 1) += 0.05;
        break;
      case 1:
        qp.B[5].col(0) *= 1.3;
        break;
      case 2:
        qp.Q[4].diagonal().array() += 0.2;
        break;
      case 3:
        qp.S[1](0, 2) += 0.01;
        break;
      case 4:
        qp.R[0] *= 2.0;
        break;
      default:
        qp.ubu[3] *= 3.0;
        break;  // changes the input scaling
    }
    const FmpcInfo a = reused.solve(qp);
    FmpcSolver fresh(d, FmpcSettings::accurate());
    const FmpcInfo b = fresh.solve(qp);
    ASSERT_EQ(a.status, SolverStatus::solved);
    ASSERT_EQ(b.status, SolverStatus::solved);
    EXPECT_EQ(a.objective, b.objective) << "change " << change;
    EXPECT_EQ(max_relative_difference(reused.solution(), fresh.solution()), 0.0) << "change " << change;
  }
}

TEST(FmpcSolver, PartialCondensingTakesTheSameStepsAsTheStageWiseRecursion) {
  // Pairing the stages changes how the Newton step is computed, not what it is: both modes must follow the
  // same iterates to rounding, with state bounds on the kept states (x_2, x_4, ...) too.
  struct Sizes {
    Eigen::Index N, nx, nu;
    bool even_state_bounds;
  };
  unsigned seed = 40;
  for (const Sizes& c : {Sizes{10, 14, 4, false}, Sizes{7, 18, 4, false}, Sizes{9, 8, 2, true},
                         Sizes{1, 6, 1, false}, Sizes{4, 12, 3, true}}) {
    const QpDimensions d{c.N, c.nx, c.nu};
    testing::RandomQpOptions o;
    o.state_bounds = c.even_state_bounds;
    OcpQp qp = random_ocp_qp(d, seed++, o);
    if (c.even_state_bounds) {
      const OcpQp bounded = random_ocp_qp(d, seed - 1);  // same data with state bounds
      for (Eigen::Index k = 2; k <= c.N; k += 2) {
        qp.lbx[k] = bounded.lbx[k];
        qp.ubx[k] = bounded.ubx[k];
      }
    }
    for (FmpcSettings s : {FmpcSettings::accurate(1e-9), FmpcSettings::real_time()}) {
      FmpcSolver paired(d, s);
      s.partial_condensing = false;
      FmpcSolver stage_wise(d, s);
      const FmpcInfo a = paired.solve(qp), b = stage_wise.solve(qp);
      ASSERT_EQ(a.status, b.status) << "N=" << c.N << " nx=" << c.nx;
      EXPECT_EQ(a.iterations, b.iterations) << "N=" << c.N << " nx=" << c.nx;
      EXPECT_LT(relative(a.objective, b.objective), 1e-9) << "N=" << c.N << " nx=" << c.nx;
      EXPECT_LT(max_relative_difference(paired.solution(), stage_wise.solution()), 1e-7)
          << "N=" << c.N << " nx=" << c.nx << " " << to_string(s.mode);
    }
  }
}

TEST(FmpcSolver, IterationLimitReturnsBestInteriorIterate) {
  const QpDimensions d{20, 8, 3};
  const OcpQp qp = random_ocp_qp(d, 77);
  FmpcSettings s = FmpcSettings::accurate();
  s.max_iterations = 2;
  FmpcSolver solver(d, s);
  const FmpcInfo info = solver.solve(qp);
  EXPECT_EQ(info.status, SolverStatus::iteration_limit);
  EXPECT_TRUE(info.best_iterate_returned);
  EXPECT_EQ(info.max_bound_violation, 0.0);
  for (const auto& u : solver.solution().u) EXPECT_TRUE(u.allFinite());
  for (const auto& x : solver.solution().x) EXPECT_TRUE(x.allFinite());
  EXPECT_TRUE(std::isfinite(info.objective));
}

TEST(FmpcSolver, InvalidSettingsThrow) {
  FmpcSettings s;
  s.kappa = -1.0;
  EXPECT_THROW(FmpcSolver(QpDimensions{2, 2, 1}, s), std::invalid_argument);
  EXPECT_THROW(FmpcSolver(QpDimensions{0, 2, 1}), std::invalid_argument);
  FmpcSettings f;
  f.warm_dual_floor = 2.0;
  EXPECT_THROW(FmpcSolver(QpDimensions{2, 2, 1}, f), std::invalid_argument);
}

TEST(OcpQpSolution, ShiftMovesStagesByOne) {
  const QpDimensions d{3, 2, 1};
  OcpQpSolution s(d);
  for (int k = 0; k <= 3; ++k) s.x[k].setConstant(k);
  for (int k = 0; k < 3; ++k) s.u[k].setConstant(10 + k);
  s.shift();
  EXPECT_EQ(s.x[0][0], 1);
  EXPECT_EQ(s.x[2][0], 3);
  EXPECT_EQ(s.x[3][0], 3);
  EXPECT_EQ(s.u[0][0], 11);
  EXPECT_EQ(s.u[2][0], 12);
}

}  // namespace
}  // namespace semiactive::solver
