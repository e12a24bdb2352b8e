// The LPV MPC's QP solvers behind their one interface: what each formulation and mode reports, and the
// condensed accurate mode's solved against an independent active-set solution of the same box QP.
#include "semiactive/control/mpc_qp_solver.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "mpc_test_support.hpp"
#include "semiactive/control/condensed_mpc_qp_solver.hpp"

namespace semiactive::control {
namespace {

using testing::SedanFixture;

RoadSequence held(const model::CornerVector& w, int horizon) {
  return w.replicate(1, horizon);
}

/// A horizon of 40 periods (0.2 s) in 8 blocks: a blocked prediction, which only the condensed
/// form can hold.
MpcCostSettings blocked_cost() {
  MpcCostSettings cost = testing::slides_cost();
  cost.horizon = 40;
  cost.input_blocks = 8;
  return cost;
}

/// J(U) = 1/2 U'HU + g'U.
double condensed_objective(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::VectorXd& U) {
  return 0.5 * U.dot(H * U) + g.dot(U);
}

TEST(MpcQpSolver, EveryFormulationAndModeReportsThroughOneInterface) {
  SedanFixture f;
  const MpcPredictionModel prediction(f.car, f.discrete, testing::slides_cost());
  const model::StateVector x = f.passive_state_after_step(20, 0.03);
  const RoadSequence road = held(f.step_road(0.03), prediction.horizon());
  model::CornerVector rho;
  ASSERT_TRUE(prediction.scheduling(x, rho));
  Eigen::MatrixXd H(prediction.variables(), prediction.variables());
  Eigen::VectorXd g(prediction.variables());
  prediction.condense(x, road, rho, H, g);

  MpcSolverSettings settings;
  settings.tolerance = 1e-10;
  double optimum[2] = {0.0, 0.0}, gap[2] = {0.0, 0.0};
  for (solver::SolveMode mode : {solver::SolveMode::accurate, solver::SolveMode::real_time}) {
    for (MpcFormulation form : {MpcFormulation::condensed, MpcFormulation::stagewise}) {
      const auto qp_solver = make_mpc_qp_solver(prediction, form, mode, settings);
      EXPECT_EQ(qp_solver->formulation(), form);
      EXPECT_EQ(qp_solver->mode(), mode);
      const MpcSolveReport r = qp_solver->solve(x, road, rho.replicate(1, prediction.horizon()), false);
      ASSERT_TRUE(solver::usable_as_command(r.status));
      EXPECT_EQ(r.status, mode == solver::SolveMode::accurate ? solver::SolverStatus::solved
                                                              : solver::SolverStatus::approximate);
      EXPECT_GT(r.iterations, 0);
      const double J = condensed_objective(H, g, qp_solver->plan());
      const auto i = static_cast<std::size_t>(form == MpcFormulation::stagewise);
      if (mode == solver::SolveMode::accurate) {
        optimum[i] = J;
        gap[i] = r.duality_gap;
      } else {  // a real-time plan is feasible, so it costs no less than the optimum
        EXPECT_GE(J, std::min(optimum[0], optimum[1]) - 1e-9 * std::fabs(optimum[0]));
      }
    }
  }
  // The two accurate solutions are the same optimum, within their gaps.
  EXPECT_NEAR(optimum[0], optimum[1], gap[0] + gap[1] + 1e-9 * std::fabs(optimum[0]));
}

TEST(MpcQpSolver, CondensedAccurateSolvedIsTheBoxQpsOptimum) {
  // A long horizon with input blocking: only the condensed form has blocks. Its solved is
  // checked against an independent method: the active set read off the barrier solution, the free
  // moves solved exactly from H_ff U_f = -(g_f + H_fa U_a), then the box and the multipliers' signs.
  SedanFixture f;
  const MpcPredictionModel prediction(f.car, f.discrete, blocked_cost());
  ASSERT_TRUE(prediction.blocked());
  CondensedMpcQpSolver qp_solver(prediction, solver::SolveMode::accurate, MpcSolverSettings{});
  const Eigen::Index n = prediction.variables();
  Eigen::VectorXd lb(n), ub(n);
  for (int b = 0; b < prediction.blocks(); ++b) {
    lb.segment<4>(4 * b) = prediction.lower();
    ub.segment<4>(4 * b) = prediction.upper();
  }
  Eigen::MatrixXd H(n, n);
  Eigen::VectorXd g(n);
  int solved = 0, with_active_bounds = 0;
  for (int k = 2; k < 120; k += 3) {
    const model::StateVector x = f.passive_state_after_step(k, 0.05);
    const RoadSequence road = held(f.step_road(0.05), prediction.horizon());
    model::CornerVector rho;
    ASSERT_TRUE(prediction.scheduling(x, rho));
    const MpcSolveReport r = qp_solver.solve(x, road, rho.replicate(1, prediction.horizon()), false);
    ASSERT_TRUE(solver::usable_as_command(r.status)) << k;
    if (r.status != solver::SolverStatus::solved) continue;
    ++solved;
    EXPECT_LE(qp_solver.relative_duality_gap(), 1e-8);
    prediction.condense(x, road, rho, H, g);
    const Eigen::VectorXd& U = qp_solver.plan();
    const Eigen::VectorXd width = ub - lb;
    std::vector<Eigen::Index> free_moves;
    Eigen::VectorXd exact = U;
    for (Eigen::Index i = 0; i < n; ++i) {
      if (U(i) - lb(i) < 1e-6 * width(i))
        exact(i) = lb(i);
      else if (ub(i) - U(i) < 1e-6 * width(i))
        exact(i) = ub(i);
      else
        free_moves.push_back(i);
    }
    const auto nf = static_cast<Eigen::Index>(free_moves.size());
    if (nf < n) ++with_active_bounds;
    Eigen::MatrixXd hff(nf, nf);
    Eigen::VectorXd rhs(nf);
    for (Eigen::Index a = 0; a < nf; ++a) {
      rhs(a) = -g(free_moves[a]);
      for (Eigen::Index i = 0; i < n; ++i) {
        const bool is_free = std::find(free_moves.begin(), free_moves.end(), i) != free_moves.end();
        if (!is_free) rhs(a) -= H(free_moves[a], i) * exact(i);
      }
      for (Eigen::Index b = 0; b < nf; ++b) hff(a, b) = H(free_moves[a], free_moves[b]);
    }
    const Eigen::VectorXd uf = hff.ldlt().solve(rhs);
    for (Eigen::Index a = 0; a < nf; ++a) exact(free_moves[a]) = uf(a);
    const Eigen::VectorXd gradient = H * exact + g;
    const double scale = std::max(gradient.cwiseAbs().maxCoeff(), g.cwiseAbs().maxCoeff());
    for (Eigen::Index i = 0; i < n; ++i) {
      EXPECT_GE(exact(i), lb(i) - 1e-6 * width(i)) << k << " " << i;
      EXPECT_LE(exact(i), ub(i) + 1e-6 * width(i)) << k << " " << i;
      if (exact(i) == lb(i)) {
        EXPECT_GE(gradient(i), -1e-6 * scale) << k << " " << i;  // the cost pushes it down
      }
      if (exact(i) == ub(i)) {
        EXPECT_LE(gradient(i), 1e-6 * scale) << k << " " << i;  // the cost pushes it up
      }
    }
    // The barrier plan costs at most its gap more than the exact optimum, and not less.
    const double J = condensed_objective(H, g, U), J_exact = condensed_objective(H, g, exact);
    EXPECT_LE(J - J_exact, r.duality_gap + 1e-9 * std::fabs(J_exact)) << k;
    EXPECT_GE(J - J_exact, -1e-9 * std::fabs(J_exact)) << k;
  }
  // Measured: solved at all 40 states, the relative certified gap 5e-12 to 1.5e-10 (tolerance 1e-8).
  EXPECT_GE(solved, 36);
  EXPECT_GE(with_active_bounds, 3);
  RecordProperty("solved", solved);
  RecordProperty("with_active_bounds", with_active_bounds);
}

TEST(MpcQpSolver, TheTrustRegionHoldsEachMoveNearTheShiftedPlanInBothForms) {
  // step_limit 0.1: every move of a solve within a tenth of the damping range of the last plan shifted
  // (of nominal damping cold), in both formulations and modes, along 60 periods of a passive run.
  SedanFixture f;
  const MpcPredictionModel prediction(f.car, f.discrete, testing::slides_cost());
  const int n = prediction.horizon();
  MpcSolverSettings settings;
  settings.step_limit = 0.1;
  const double radius = 0.1 * (prediction.bounds().c_max - prediction.bounds().c_min);
  for (solver::SolveMode mode : {solver::SolveMode::accurate, solver::SolveMode::real_time}) {
    for (MpcFormulation form : {MpcFormulation::condensed, MpcFormulation::stagewise}) {
      const auto qp_solver = make_mpc_qp_solver(prediction, form, mode, settings);
      Eigen::VectorXd shifted = Eigen::VectorXd::Zero(prediction.variables());
      int at_the_region = 0;
      for (int k = 0; k < 60; ++k) {
        const model::StateVector x = f.passive_state_after_step(20 + k, 0.05);
        model::CornerVector rho;
        ASSERT_TRUE(prediction.scheduling(x, rho));
        const MpcSolveReport r = qp_solver->solve(x, held(f.step_road(0.05), n), rho.replicate(1, n), k > 0);
        ASSERT_TRUE(solver::usable_as_command(r.status)) << k;
        const Eigen::VectorXd& plan = qp_solver->plan();
        for (Eigen::Index i = 0; i < plan.size(); ++i) {
          const double step = std::abs(plan(i) - shifted(i));
          ASSERT_LE(step, radius * (1.0 + 1e-7)) << k << " " << i;
          ASSERT_GE(plan(i), prediction.lower()(i % 4) - 1e-9) << k << " " << i;
          ASSERT_LE(plan(i), prediction.upper()(i % 4) + 1e-9) << k << " " << i;
          if (step > (1.0 - 1e-3) * radius) ++at_the_region;
        }
        // The next solve's centre: this plan shifted by a period, the last move held.
        shifted.head(4 * (n - 1)) = plan.tail(4 * (n - 1));
        shifted.tail<4>() = plan.tail<4>();
      }
      RecordProperty(std::string(form == MpcFormulation::condensed ? "condensed" : "stagewise") +
                         (mode == solver::SolveMode::accurate ? "_accurate" : "_real_time"),
                     at_the_region);
      // Measured: 1106 to 1112 of the 2400 moves at the edge solved accurately, 149 to 316 in real time.
      EXPECT_GE(at_the_region, 50) << "the region seldom bound: the test would not see it";
    }
  }
}

TEST(MpcQpSolver, RefusesATrustRegionOutsideTheRange) {
  SedanFixture f;
  const MpcPredictionModel prediction(f.car, f.discrete, testing::slides_cost());
  for (double bad : {0.0, -0.1, 1.5, std::nan("")}) {
    MpcSolverSettings settings;
    settings.step_limit = bad;
    for (MpcFormulation form : {MpcFormulation::condensed, MpcFormulation::stagewise}) {
      try {
        make_mpc_qp_solver(prediction, form, solver::SolveMode::real_time, settings);
        ADD_FAILURE() << bad;
      } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("step_limit"), std::string::npos) << e.what();
      }
    }
  }
}

TEST(MpcQpSolver, BothFormsFindTheSameOptimumInTheTrustRegion) {
  // Cold (the region about nominal damping), solved accurately: the condensed barrier path and FMPC's
  // primal-dual method on the stage-wise QP, two methods on one QP, agree within their gaps.
  SedanFixture f;
  const MpcPredictionModel prediction(f.car, f.discrete, testing::slides_cost());
  const int n = prediction.horizon();
  MpcSolverSettings settings;
  settings.step_limit = 0.1;
  settings.tolerance = 1e-10;
  const auto condensed =
      make_mpc_qp_solver(prediction, MpcFormulation::condensed, solver::SolveMode::accurate, settings);
  const auto stagewise =
      make_mpc_qp_solver(prediction, MpcFormulation::stagewise, solver::SolveMode::accurate, settings);
  Eigen::MatrixXd H(prediction.variables(), prediction.variables());
  Eigen::VectorXd g(prediction.variables());
  int compared = 0;
  for (int k = 0; k < 60; k += 3) {
    const model::StateVector x = f.passive_state_after_step(20 + k, 0.05);
    const RoadSequence road = held(f.step_road(0.05), n);
    model::CornerVector rho;
    ASSERT_TRUE(prediction.scheduling(x, rho));
    const MpcSolveReport rc = condensed->solve(x, road, rho.replicate(1, n), false);
    const MpcSolveReport rs = stagewise->solve(x, road, rho.replicate(1, n), false);
    ASSERT_TRUE(solver::usable_as_command(rc.status) && solver::usable_as_command(rs.status)) << k;
    if (rc.status != solver::SolverStatus::solved || rs.status != solver::SolverStatus::solved) continue;
    ++compared;
    prediction.condense(x, road, rho, H, g);
    const double jc = condensed_objective(H, g, condensed->plan());
    const double js = condensed_objective(H, g, stagewise->plan());
    EXPECT_NEAR(jc, js, rc.duality_gap + rs.duality_gap + 1e-9 * std::fabs(jc)) << k;
    EXPECT_LE(condensed->plan().cwiseAbs().maxCoeff(),
              0.1 * (prediction.bounds().c_max - prediction.bounds().c_min) * (1.0 + 1e-9));
  }
  EXPECT_GE(compared, 15);
}

TEST(MpcQpSolver, ANonFiniteProblemIsNeverUsableAsACommand) {
  SedanFixture f;
  const MpcPredictionModel prediction(f.car, f.discrete, testing::slides_cost());
  model::StateVector x = f.passive_state_after_step(20, 0.03);
  x(3) = std::numeric_limits<double>::quiet_NaN();
  const RoadSequence road = held(f.step_road(0.03), prediction.horizon());
  const SchedulingSequence rho = SchedulingSequence::Constant(4, prediction.horizon(), 0.2);
  for (solver::SolveMode mode : {solver::SolveMode::accurate, solver::SolveMode::real_time})
    for (MpcFormulation form : {MpcFormulation::condensed, MpcFormulation::stagewise}) {
      const auto qp_solver = make_mpc_qp_solver(prediction, form, mode, MpcSolverSettings{});
      EXPECT_FALSE(solver::usable_as_command(qp_solver->solve(x, road, rho, false).status));
    }
}

TEST(MpcQpSolver, TheStagewiseFormHasOneMovePerPeriod) {
  SedanFixture f;
  const MpcPredictionModel prediction(f.car, f.discrete, blocked_cost());
  try {
    make_mpc_qp_solver(prediction, MpcFormulation::stagewise, solver::SolveMode::real_time,
                       MpcSolverSettings{});
    FAIL() << "a blocked prediction in stage-wise form was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("input_blocks"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace semiactive::control
