/// FMPC with general rows lg <= C x + D u <= ug: agreement with IPOPT, the KKT conditions with the rows'
/// multipliers, a row equal to a box bound giving the box's answer, real-time mode, infeasible rows, warm
/// starts, and the caller's statement of which matrices changed.
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "ipopt_reference.hpp"
#include "kkt_check.hpp"
#include "random_ocp_qp.hpp"
#include "semiactive/solver/fmpc_solver.hpp"

namespace semiactive::solver {
namespace {

using testing::kkt_residuals;
using testing::solve_with_ipopt;

double relative(double a, double b) {
  return std::abs(a - b) / std::max(1.0, std::abs(b));
}

/// The random problem (input bounds only, so any admissible input sequence is feasible) with two rows per
/// stage, a travel x_a - x_b and a force c x_a + u_j, and a terminal travel. Each row gets one side halfway
/// between its value at a feasible trajectory (inputs at the middle of their box, states simulated) and its
/// value at the optimum without rows: the problem stays feasible and every row is active at its optimum.
OcpQp with_general_rows(const QpDimensions& box_dims, unsigned seed) {
  testing::RandomQpOptions o;
  o.state_bounds = false;
  const OcpQp box = testing::random_ocp_qp(box_dims, seed, o);
  FmpcSolver reference(box_dims, FmpcSettings::accurate(1e-10));
  EXPECT_EQ(reference.solve(box).status, SolverStatus::solved);
  const OcpQpSolution& opt = reference.solution();
  OcpQp qp = testing::with_rows(box, 2, 1);
  const QpDimensions& d = qp.dims;
  const Eigen::Index a = 0, b = d.nx > 1 ? 1 : 0;
  Eigen::VectorXd x = qp.x0;
  for (std::size_t k = 0; k <= static_cast<std::size_t>(d.N); ++k) {
    const bool terminal = k == static_cast<std::size_t>(d.N);
    Eigen::VectorXd u = Eigen::VectorXd::Zero(d.nu);
    if (!terminal)
      for (Eigen::Index j = 0; j < d.nu; ++j) {
        const double lo = qp.lbu[k][j], hi = qp.ubu[k][j];
        u[j] = std::isfinite(lo) && std::isfinite(hi)
                   ? 0.5 * (lo + hi)
                   : (std::isfinite(lo) ? lo + 0.1 : (std::isfinite(hi) ? hi - 0.1 : 0.0));
      }
    qp.C[k](0, a) = 1.0;
    if (b != a) qp.C[k](0, b) = -1.0;
    if (!terminal) {
      qp.C[k](1, a) = 0.7;
      qp.D[k](1, static_cast<Eigen::Index>(k) % d.nu) = 1.0;
    }
    for (Eigen::Index i = 0; i < qp.C[k].rows(); ++i) {
      double feasible = qp.C[k].row(i).dot(x), optimal = qp.C[k].row(i).dot(opt.x[k]);
      if (!terminal) {
        feasible += qp.D[k].row(i).dot(u);
        optimal += qp.D[k].row(i).dot(opt.u[k]);
      }
      const double side = 0.5 * (feasible + optimal);
      if (k == 0 && i == 0) continue;  // x_0 is fixed: a row of x_0 alone is a constant
      if (optimal > feasible)
        qp.ug[k][i] = side;
      else
        qp.lg[k][i] = side;
    }
    if (!terminal) x = qp.A[k] * x + qp.B[k] * u + qp.b[k];
  }
  return qp;
}

struct Size {
  Eigen::Index N, nx, nu;
};
const Size kSizes[] = {{1, 2, 1}, {5, 4, 2}, {10, 14, 4}, {10, 18, 4}, {30, 6, 3}};

TEST(FmpcGeneralRows, AccurateModeMatchesIpoptAndSatisfiesKktWithRowMultipliers) {
  unsigned seed = 300;
  for (const Size& s : kSizes) {
    const OcpQp qp = with_general_rows(QpDimensions{s.N, s.nx, s.nu}, seed++);
    const auto ref = solve_with_ipopt(qp);
    ASSERT_TRUE(ref.success) << "N=" << s.N << " nx=" << s.nx;
    FmpcSolver solver(qp.dims, FmpcSettings::accurate(1e-9));
    const FmpcInfo info = solver.solve(qp);
    ASSERT_EQ(info.status, SolverStatus::solved) << "N=" << s.N << " nx=" << s.nx << " " << info.detail;
    EXPECT_LT(relative(info.objective, ref.objective), 1e-7) << info.objective << " vs " << ref.objective;
    const OcpQpSolution& sol = solver.solution();
    EXPECT_LE(max_bound_violation(qp, sol), 1e-8);
    // The rows bind: their multipliers carry the stationarity (without them it would not hold).
    double largest = 0.0;
    for (std::size_t k = 0; k < sol.lam_lg.size(); ++k)
      largest = std::max({largest, sol.lam_lg[k].maxCoeff(), sol.lam_ug[k].maxCoeff()});
    EXPECT_GT(largest, 1e-3);
    const auto kkt = kkt_residuals(qp, sol);
    EXPECT_LT(kkt.stationarity, 1e-7) << "N=" << s.N << " nx=" << s.nx;
    EXPECT_LT(kkt.primal, 1e-8);
    EXPECT_LT(kkt.complementarity, 1e-7);
    EXPECT_LT(kkt.dual_sign, 1e-12);
  }
}

TEST(FmpcGeneralRows, RowOfOneVariableGivesTheAnswerOfTheSameBoxBound) {
  // The same bounds on x_k[0] and u_k[1] once as boxes and once as general rows (C = e_0', D = e_1').
  const QpDimensions d{8, 5, 2};
  testing::RandomQpOptions o;
  o.infinite_fraction = 0.0;
  const OcpQp box = testing::random_ocp_qp(d, 41, o);
  OcpQp rows = testing::with_rows(box, 2, 1);
  const QpDimensions dg = rows.dims;
  for (std::size_t k = 0; k <= 8; ++k) {
    rows.C[k](0, 0) = 1.0;
    rows.lg[k][0] = k == 0 ? -kInfinity : box.lbx[k][0];
    rows.ug[k][0] = k == 0 ? kInfinity : box.ubx[k][0];
    rows.lbx[k][0] = -kInfinity;
    rows.ubx[k][0] = kInfinity;
    if (k == 8) break;
    rows.D[k](1, 1) = 1.0;
    rows.lg[k][1] = box.lbu[k][1];
    rows.ug[k][1] = box.ubu[k][1];
    rows.lbu[k][1] = -kInfinity;
    rows.ubu[k][1] = kInfinity;
  }
  FmpcSolver box_solver(d, FmpcSettings::accurate(1e-10)), row_solver(dg, FmpcSettings::accurate(1e-10));
  ASSERT_EQ(box_solver.solve(box).status, SolverStatus::solved);
  ASSERT_EQ(row_solver.solve(rows).status, SolverStatus::solved);
  const OcpQpSolution &a = box_solver.solution(), &b = row_solver.solution();
  EXPECT_LT(relative(objective(rows, b), objective(box, a)), 1e-9);
  for (std::size_t k = 0; k < 8; ++k) {
    EXPECT_LT((a.u[k] - b.u[k]).lpNorm<Eigen::Infinity>(), 1e-5) << "stage " << k;
    EXPECT_NEAR(a.lam_ubu[k][1] - a.lam_lbu[k][1], b.lam_ug[k][1] - b.lam_lg[k][1], 1e-5);
    EXPECT_NEAR(a.lam_ubx[k + 1][0] - a.lam_lbx[k + 1][0], b.lam_ug[k + 1][0] - b.lam_lg[k + 1][0], 1e-5);
  }
}

TEST(FmpcGeneralRows, RealTimeModeEndsNearTheOptimumInsideTheRows) {
  for (const Size& s : {Size{10, 14, 4}, Size{10, 18, 4}}) {
    const OcpQp qp = with_general_rows(QpDimensions{s.N, s.nx, s.nu}, 7);
    FmpcSolver accurate(qp.dims, FmpcSettings::accurate(1e-10));
    ASSERT_EQ(accurate.solve(qp).status, SolverStatus::solved);
    const double optimum = objective(qp, accurate.solution());
    // Enough fixed-kappa Newton steps to solve the barrier problem (from a cold start with kappa 1e-4 about
    // 40): the rows' defects vanish, the iterate is inside every row, and the objective is above the optimum
    // by at most the barrier's gap m kappa.
    FmpcSolver rt(qp.dims, FmpcSettings::real_time(1e-4, 200));
    const FmpcInfo info = rt.solve(qp);
    ASSERT_EQ(info.status, SolverStatus::approximate) << info.detail;
    EXPECT_LT(info.relative_primal_residual, 1e-9);
    EXPECT_LE(max_bound_violation(qp, rt.solution()), 1e-9);
    const double f = objective(qp, rt.solution());
    EXPECT_GE(f, optimum - 1e-8 * std::abs(optimum));
    EXPECT_LE(f - optimum, 1.01 * info.duality_gap + 1e-9);
    // Five steps (the real-time default) from the solution shifted as in closed loop stay finite.
    FmpcSolver five(qp.dims, FmpcSettings::real_time());
    OcpQpSolution warm = accurate.solution();
    warm.shift();
    const FmpcInfo short_info = five.solve(qp, warm);
    EXPECT_TRUE(has_solution(short_info.status));
    EXPECT_TRUE(std::isfinite(short_info.objective));
  }
}

TEST(FmpcGeneralRows, RowsBeyondReachAreReportedPrimalInfeasible) {
  OcpQp qp = with_general_rows(QpDimensions{6, 4, 2}, 11);
  // A row of x_1 bounded below beyond what any admissible u_0 reaches.
  const Eigen::RowVectorXd c = Eigen::RowVectorXd::Ones(4);
  qp.C[1].row(0) = c;
  qp.D[1].row(0).setZero();
  const double reach = testing::reach_of_first_state(qp, c);
  qp.lg[1][0] = reach + 1.0;
  qp.ug[1][0] = kInfinity;
  EXPECT_TRUE(solve_with_ipopt(qp).infeasible || !solve_with_ipopt(qp).success);
  FmpcSolver accurate(qp.dims, FmpcSettings::accurate());
  EXPECT_EQ(accurate.solve(qp).status, SolverStatus::primal_infeasible);
  FmpcSolver rt(qp.dims, FmpcSettings::real_time());
  const FmpcInfo info = rt.solve(qp);
  EXPECT_NE(info.status, SolverStatus::solved);
  EXPECT_TRUE(std::isfinite(info.objective));
}

TEST(FmpcGeneralRows, WarmStartFromTheSolutionConvergesInFewIterations) {
  const OcpQp qp = with_general_rows(QpDimensions{10, 14, 4}, 21);
  FmpcSolver solver(qp.dims, FmpcSettings::accurate(1e-9));
  const FmpcInfo cold = solver.solve(qp);
  ASSERT_EQ(cold.status, SolverStatus::solved);
  FmpcSettings s = FmpcSettings::accurate(1e-9);
  s.interior_margin = 1e-6;
  solver.set_settings(s);
  const OcpQpSolution warm = solver.solution();
  const FmpcInfo again = solver.solve(qp, warm);
  ASSERT_EQ(again.status, SolverStatus::solved);
  EXPECT_LT(again.iterations, cold.iterations);
  EXPECT_LT(relative(again.objective, cold.objective), 1e-8);
}

TEST(FmpcGeneralRows, OnlyTheMatricesTheCallerSaysChangedAreTakenAgain) {
  const QpDimensions d{6, 4, 2};
  OcpQp qp = with_general_rows(d, 31);
  FmpcSolver reused(qp.dims, FmpcSettings::accurate(1e-10));
  ASSERT_EQ(reused.solve(qp).status, SolverStatus::solved);
  const double before = reused.solution().u[0][0];
  // B and D rewritten, and said so: the reused solver answers as a fresh one.
  for (auto& b : qp.B) b *= 1.3;
  for (auto& m : qp.D) m *= 0.8;
  MatrixChanges changed = MatrixChanges::none();
  changed.B = changed.D = true;
  ASSERT_EQ(reused.solve(qp, changed).status, SolverStatus::solved);
  FmpcSolver fresh(qp.dims, FmpcSettings::accurate(1e-10));
  ASSERT_EQ(fresh.solve(qp).status, SolverStatus::solved);
  EXPECT_LT((reused.solution().u[0] - fresh.solution().u[0]).lpNorm<Eigen::Infinity>(), 1e-7);
  EXPECT_GT(std::abs(fresh.solution().u[0][0] - before), 1e-4);  // the change mattered
  // Not said: the solver keeps the matrices it was last given (nothing is compared), and answers the
  // previous problem.
  const OcpQpSolution previous = reused.solution();
  for (auto& b : qp.B) b *= 1.3;
  ASSERT_EQ(reused.solve(qp, MatrixChanges::none()).status, SolverStatus::solved);
  EXPECT_LT((reused.solution().u[0] - previous.u[0]).lpNorm<Eigen::Infinity>(), 1e-7);
}

}  // namespace
}  // namespace semiactive::solver
