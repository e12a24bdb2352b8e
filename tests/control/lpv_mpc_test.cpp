#include "semiactive/control/lpv_mpc.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <string_view>

#include "../support/allocation_counter.hpp"
#include "mpc_test_support.hpp"
#include "semiactive/control/clipped_mpc.hpp"
#include "semiactive/control/condensed_mpc_qp_solver.hpp"
#include "semiactive/control/stagewise_mpc_qp_solver.hpp"
#include "semiactive/ocp_qp_io/ocp_qp_json.hpp"
#include "semiactive/optimal/optimal_mpc.hpp"

namespace semiactive::control {
namespace {

using catalogue::controller_catalogue;
using catalogue::make_controller;
using realtime_catalogue::ControllerInfo;
using testing::SedanFixture;

void expect_admissible(const DampingCommand& c, const model::DampingBounds& b) {
  for (int i = 0; i < 4; ++i) {
    EXPECT_TRUE(std::isfinite(c.damping(i)));
    EXPECT_GE(c.damping(i), b.c_min);
    EXPECT_LE(c.damping(i), b.c_max);
  }
}

/// lpv-mpc-exact solved to 1e-10: where rho ~ 0 the cost is so flat in the damping that 1e-8 (the
/// default) leaves the minimiser 3e-3 N s/m from the closed form.
LpvMpcSettings exact() {
  LpvMpcSettings s = testing::slides_lpv_mpc();
  s.method = LpvMpcMethod::accurate;
  s.solver.tolerance = 1e-10;
  return s;
}

TEST(LpvMpc, ExactEqualsClippedWhenBoundsAreInactive) {
  SedanFixture f;
  LpvMpc mpc(f.car, f.discrete, exact());
  ClippedMpc clipped(f.car, f.discrete, testing::slides_cost());
  const MpcPredictionModel& m = clipped.prediction();
  int checked = 0;
  for (int steps : {5, 20, 60, 120}) {
    for (double height : {0.001, 0.002, 0.003, 0.005}) {
      const model::StateVector x = f.passive_state_after_step(steps, height);
      const model::CornerVector w = f.step_road(height);
      const ControllerInput in{0.0, nullptr, &x, &w};
      const DampingCommand a = clipped.compute(in);
      // Only where the unconstrained minimiser stays well inside the box at every stage.
      const Eigen::VectorXd& U = clipped.unconstrained_solution();
      bool inactive = true;
      for (int k = 0; k < m.horizon(); ++k)
        for (int c = 0; c < 4; ++c)
          inactive = inactive && U(4 * k + c) > m.lower()(c) + 50.0 && U(4 * k + c) < m.upper()(c) - 50.0;
      if (!inactive) continue;
      mpc.reset();
      const DampingCommand b = mpc.compute(in);
      ASSERT_FALSE(b.fallback);
      EXPECT_EQ(mpc.report().status, solver::SolverStatus::solved);
      EXPECT_LT((a.damping - b.damping).cwiseAbs().maxCoeff(), 1e-3)
          << "steps " << steps << " height " << height;
      // and the whole horizon, not only the first move
      for (int k = 0; k < m.horizon(); ++k)
        EXPECT_LT((mpc.plan().segment(4 * k, 4) - U.segment(4 * k, 4)).cwiseAbs().maxCoeff(), 1e-3);
      ++checked;
    }
  }
  EXPECT_GE(checked, 3);
}

TEST(LpvMpc, CommandAdmissibleForZeroRho) {
  SedanFixture f;
  for (bool accurate : {false, true}) {
    LpvMpcSettings s = testing::slides_lpv_mpc();
    s.method = accurate ? LpvMpcMethod::accurate : LpvMpcMethod::condensed;
    LpvMpc mpc(f.car, f.discrete, s);
    const model::StateVector x = model::StateVector::Zero();
    const model::CornerVector w = model::CornerVector::Zero();
    const DampingCommand c = mpc.compute({0.0, nullptr, &x, &w});
    expect_admissible(c, mpc.prediction().bounds());
    EXPECT_FALSE(c.fallback);
    // No input has any effect at rho = 0: the input weight keeps it at nominal (the real-time barrier
    // pulls it towards the box centre by about kappa of the range).
    const model::DampingBounds& b = mpc.prediction().bounds();
    EXPECT_LT((c.damping - b.nominal).cwiseAbs().maxCoeff(), accurate ? 1.0 : 0.01 * (b.c_max - b.c_min));
  }
}

TEST(LpvMpc, CommandAdmissibleForHugeRho) {
  SedanFixture f;
  for (bool accurate : {false, true}) {
    LpvMpcSettings s = testing::slides_lpv_mpc();
    s.method = accurate ? LpvMpcMethod::accurate : LpvMpcMethod::condensed;
    LpvMpc mpc(f.car, f.discrete, s);
    for (double scale : {1e2, 1e4, 1e8}) {
      const model::StateVector x = scale * f.passive_state_after_step(30);
      const model::CornerVector w = scale * f.step_road();
      const DampingCommand c = mpc.compute({0.0, nullptr, &x, &w});
      expect_admissible(c, mpc.prediction().bounds());
      EXPECT_LE(mpc.scheduling().cwiseAbs().maxCoeff(), s.cost.max_deflection_rate);
    }
  }
}

TEST(LpvMpc, NonFiniteEstimateFallsBackToNominal) {
  SedanFixture f;
  LpvMpc mpc(f.car, f.discrete, testing::slides_lpv_mpc());
  const model::CornerVector w = f.step_road();
  model::StateVector x = f.passive_state_after_step(30);
  ASSERT_FALSE(mpc.compute({0.0, nullptr, &x, &w}).fallback);
  for (double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    for (int i : {0, 8, 13}) {
      model::StateVector y = x;
      y(i) = bad;
      const DampingCommand c = mpc.compute({0.0, nullptr, &y, &w});
      EXPECT_TRUE(c.fallback);
      EXPECT_EQ(c.damping, mpc.prediction().bounds().nominal);
    }
    model::CornerVector v = w;
    v(2) = bad;
    const DampingCommand c = mpc.compute({0.0, nullptr, &x, &v});
    EXPECT_TRUE(c.fallback);
    EXPECT_EQ(c.damping, mpc.prediction().bounds().nominal);
  }
  const DampingCommand none = mpc.compute({0.0, nullptr, nullptr, nullptr});
  EXPECT_TRUE(none.fallback);
  // and it recovers on the next good estimate (cold start)
  EXPECT_FALSE(mpc.compute({0.0, nullptr, &x, &w}).fallback);
}

/// The stage-wise QP lpv-mpc solved in its last compute() at the state x, from its prediction model,
/// road sequence and scheduling.
solver::OcpQp last_qp(const LpvMpc& mpc, const model::StateVector& x) {
  solver::OcpQp qp = mpc.prediction().make_qp();
  mpc.prediction().update(qp, x, mpc.road_sequence(), mpc.scheduling());
  return qp;
}

const CondensedMpcQpSolver& condensed_solver(const LpvMpc& mpc) {
  return dynamic_cast<const CondensedMpcQpSolver&>(mpc.qp_solver());
}

const StagewiseMpcQpSolver& stagewise_solver(const LpvMpc& mpc) {
  return dynamic_cast<const StagewiseMpcQpSolver&>(mpc.qp_solver());
}

TEST(LpvMpc, WarmStartChangesTheResultByNoMoreThanTheTolerance) {
  SedanFixture f;
  LpvMpcSettings s = testing::slides_lpv_mpc();
  s.solver.newton_steps = 60;  // run the barrier problem to convergence: its minimiser is unique
  s.solver.gap_fraction = 0.0;
  LpvMpc warm(f.car, f.discrete, s);
  LpvMpc cold(f.car, f.discrete, s);
  const model::CornerVector w = f.step_road(0.03);
  for (int k = 10; k < 80; ++k) {
    const model::StateVector x = f.passive_state_after_step(k, 0.03);
    const DampingCommand a = warm.compute({0.0, nullptr, &x, &w});  // warm started from step k-1
    cold.reset();
    const DampingCommand b = cold.compute({0.0, nullptr, &x, &w});
    ASSERT_FALSE(a.fallback);
    ASSERT_FALSE(b.fallback);
    // Both stopped on the Newton-decrement tolerance (1e-10, scaled): the plans agree to that level.
    ASSERT_LT(condensed_solver(warm).barrier_info().decrement, 1e-10);
    ASSERT_LT(condensed_solver(cold).barrier_info().decrement, 1e-10);
    // Compare by cost and by force: where |rho| ~ 0 a damping is nearly free, so the plans may differ
    // there by more than the tolerance in N s/m without any difference in cost or force.
    Eigen::MatrixXd H(warm.prediction().variables(), warm.prediction().variables());
    Eigen::VectorXd g(warm.prediction().variables());
    warm.prediction().condense(x, w, warm.scheduling(), H, g);
    auto J = [&](const Eigen::VectorXd& U) { return 0.5 * U.dot(H * U) + g.dot(U); };
    // The solver's tolerance on the cost: the barrier problem's duality gap 2 n kappa' (both converged).
    EXPECT_NEAR(J(warm.plan()), J(cold.plan()), cold.report().duality_gap) << k;
    // Forces: measured at most 0.024 N apart (the integrated cost, at the transient's start), against
    // damper forces of hundreds of newtons.
    const model::CornerVector df = (a.damping - b.damping).cwiseProduct(warm.scheduling());
    EXPECT_LT(df.cwiseAbs().maxCoeff(), 0.05) << k;  // [N]
  }
}

TEST(LpvMpc, RealTimeModeIsNearTheExactOptimumAlongATrajectory) {
  SedanFixture f;
  LpvMpc rt(f.car, f.discrete, testing::slides_lpv_mpc());
  LpvMpc ex(f.car, f.discrete, exact());
  LpvMpcSettings stagewise = testing::slides_lpv_mpc();
  stagewise.method = LpvMpcMethod::stagewise;
  LpvMpc sw(f.car, f.discrete, stagewise);
  const model::CornerVector w = f.step_road(0.03);
  double worst_rt = 0.0, worst_sw = 0.0, mean_rt = 0.0;
  for (int k = 1; k < 100; ++k) {
    const model::StateVector x = f.passive_state_after_step(k, 0.03);
    const DampingCommand a = rt.compute({0.0, nullptr, &x, &w});
    ex.compute({0.0, nullptr, &x, &w});
    const DampingCommand c = sw.compute({0.0, nullptr, &x, &w});
    expect_admissible(a, rt.prediction().bounds());
    expect_admissible(c, rt.prediction().bounds());
    ASSERT_EQ(ex.report().status, solver::SolverStatus::solved);
    ASSERT_FALSE(ex.condensed());
    // Compare plans by the cost they achieve: where |rho| ~ 0 the damping is nearly free (the force
    // c rho is ~0 whatever c), so the commands themselves may differ without any cost to speak of.
    const solver::OcpQp qp = last_qp(ex, x);
    EXPECT_TRUE(qp.B[0].isApprox(stagewise_solver(ex).qp().B[0]));
    const double optimum = testing::qp_objective(qp, ex.plan());
    const double scale = std::fabs(optimum) + 1e-3;
    worst_rt = std::max(worst_rt, (testing::qp_objective(qp, rt.plan()) - optimum) / scale);
    mean_rt += (testing::qp_objective(qp, rt.plan()) - optimum) / scale / 99.0;
    worst_sw = std::max(worst_sw, (testing::qp_objective(qp, sw.plan()) - optimum) / scale);
    EXPECT_GE(testing::qp_objective(qp, rt.plan()) - optimum, -1e-6 * scale);  // exact is optimal
  }
  // Measured (the defaults: kappa 1e-4, at most 10 Newton steps, early stop at 1 % of the gap, integrated
  // cost): mean 0.41 %, worst 11 % at the very first steps of the transient, where the optimal cost is
  // small and the warm start is far (kappa 1e-3 with 5 steps: 2.1 % and 37 %; docs/mpc.md); recorded as
  // test properties.
  EXPECT_LT(mean_rt, 0.01) << "condensed real-time mode: mean relative excess cost";
  EXPECT_LT(worst_rt, 0.2) << "condensed real-time mode: worst relative excess cost";
  RecordProperty("stagewise_worst_excess", std::to_string(worst_sw));
  RecordProperty("condensed_mean_excess", std::to_string(mean_rt));
  RecordProperty("condensed_worst_excess", std::to_string(worst_rt));
}

TEST(LpvMpc, CondensedBarrierSolverMatchesFmpcOnTheSameQp) {
  // The condensed barrier solver, run to convergence with a small kappa, against FMPC accurate mode.
  SedanFixture f;
  LpvMpcSettings s = testing::slides_lpv_mpc();
  s.solver.relative_kappa = 1e-8;
  s.solver.newton_steps = 200;
  LpvMpc condensed(f.car, f.discrete, s);
  LpvMpc fmpc(f.car, f.discrete, exact());
  const model::CornerVector w = f.step_road(0.03);
  for (int k : {3, 12, 25, 50}) {
    const model::StateVector x = f.passive_state_after_step(k, 0.03);
    condensed.compute({0.0, nullptr, &x, &w});
    fmpc.compute({0.0, nullptr, &x, &w});
    const double optimum = testing::qp_objective(last_qp(fmpc, x), fmpc.plan());
    EXPECT_NEAR(testing::qp_objective(last_qp(fmpc, x), condensed.plan()), optimum,
                1e-6 * std::fabs(optimum) + 1e-9)
        << k;
    // and the forces of the first move agree (the damping itself is free where rho ~ 0)
    const model::CornerVector rho = condensed.scheduling();
    const model::CornerVector df = (condensed.plan().head<4>() - fmpc.plan().head<4>()).cwiseProduct(rho);
    EXPECT_LT(df.cwiseAbs().maxCoeff(), 1e-3 * 4000.0 * rho.cwiseAbs().maxCoeff() + 1e-6) << k;
  }
}

TEST(LpvMpc, ComputeDoesNotAllocate) {
  SedanFixture f;
  for (int mode = 0; mode < 6; ++mode) {
    LpvMpcSettings s = testing::slides_lpv_mpc();
    s.method = mode % 3 == 0   ? LpvMpcMethod::condensed
               : mode % 3 == 1 ? LpvMpcMethod::accurate
                               : LpvMpcMethod::stagewise;
    if (mode >= 3) s.solver.step_limit = 0.2;  // the trust region's boxes, set every solve
    LpvMpc mpc(f.car, f.discrete, s);
    const model::CornerVector w = f.step_road(0.03);
    std::vector<model::StateVector> xs;
    for (int k = 1; k < 30; ++k) xs.push_back(f.passive_state_after_step(k, 0.03));
    model::StateVector nan_state = xs[0];
    nan_state(3) = std::nan("");
    testing::AllocationCounter counter;
    for (const model::StateVector& x : xs) mpc.compute({0.0, nullptr, &x, &w});
    mpc.compute({0.0, nullptr, &nan_state, &w});
    EXPECT_EQ(counter.allocations(), 0u) << "mode " << mode;
  }
}

TEST(ClippedMpc, ComputeDoesNotAllocateAndClips) {
  SedanFixture f;
  ClippedMpc mpc(f.car, f.discrete, testing::slides_cost());
  const model::CornerVector w = f.step_road(0.05);
  std::vector<model::StateVector> xs;
  for (int k = 1; k < 30; ++k) xs.push_back(f.passive_state_after_step(k, 0.05));
  std::vector<DampingCommand> out(xs.size());
  testing::AllocationCounter counter;
  for (std::size_t i = 0; i < xs.size(); ++i) out[i] = mpc.compute({0.0, nullptr, &xs[i], &w});
  EXPECT_EQ(counter.allocations(), 0u);
  bool saturated = false;
  for (const DampingCommand& c : out) {
    expect_admissible(c, mpc.prediction().bounds());
    for (int i = 0; i < 4; ++i)
      saturated = saturated || c.damping(i) == mpc.prediction().bounds().c_min ||
                  c.damping(i) == mpc.prediction().bounds().c_max;
  }
  EXPECT_TRUE(saturated) << "a 5 cm step should drive the unconstrained optimum out of the box";
}

TEST(MpcFactory, BuildsEveryMpcLawByName) {
  SedanFixture f;
  for (const char* name : {"lpv-mpc", "lpv-mpc-exact", "clipped-mpc", "optimal-mpc"}) {
    if (std::string_view(name) == "optimal-mpc" && !optimal::optimal_mpc_available()) {
      EXPECT_THROW((void)make_controller(name, f.context), std::runtime_error);  // built without IPOPT
      continue;
    }
    auto law = make_controller(name, f.context);
    ASSERT_NE(law, nullptr);
    EXPECT_EQ(law->name(), name);
  }
  bool listed = false;
  for (const ControllerInfo& i : controller_catalogue()) listed = listed || i.name == "lpv-mpc";
  EXPECT_TRUE(listed);
}

TEST(MpcFactory, ReadsSettings) {
  SedanFixture f;
  testing::ParsedSettings t(
      "horizon = 6\nheave_acceleration_weight = 2.0\nroll_weight = 3\nheave_weight = 0.5\npitch_weight = 1\n"
      "travel_weight = 0.1\nheave_acceleration_max = 4\nroll_max = 0.02\nheave_max = 0.03\npitch_max = 0.02\n"
      "travel_max = 0.05\ninput_weight = 0.01\nmax_deflection_rate = 2\nstagewise_kappa = 0.05\nnewton_steps "
      "= 3\n"
      "tolerance = 1e-7\ngap_fraction = 0.2\nformulation = \"stagewise\"\n");
  auto law = make_controller("lpv-mpc", f.context, &t.table);
  const auto& mpc = dynamic_cast<const LpvMpc&>(*law);
  EXPECT_EQ(mpc.prediction().horizon(), 6);
  EXPECT_DOUBLE_EQ(mpc.prediction().settings().roll_weight, 3.0);
  EXPECT_DOUBLE_EQ(mpc.prediction().settings().travel_max, 0.05);
  EXPECT_FALSE(mpc.condensed());
  EXPECT_EQ(stagewise_solver(mpc).fmpc().settings().max_newton_steps, 3);
  EXPECT_DOUBLE_EQ(stagewise_solver(mpc).fmpc().settings().kappa, 0.05);
  EXPECT_DOUBLE_EQ(mpc.settings().solver.gap_fraction, 0.2);
  EXPECT_DOUBLE_EQ(mpc.settings().solver.tolerance, 1e-7);
}

TEST(MpcFactory, EachBarrierWeightKeyReachesItsOwnSolver) {
  // The condensed solver's kappa is relative to its scaled Hessian, FMPC's to its scaled objective: the
  // two are different quantities, each with its key, and the wrong one for a formulation is an error.
  SedanFixture f;
  testing::ParsedSettings condensed("kappa = 3e-4\n");
  auto a = make_controller("lpv-mpc", f.context, &condensed.table);
  const auto& ca = dynamic_cast<const LpvMpc&>(*a);
  EXPECT_TRUE(ca.condensed());
  EXPECT_DOUBLE_EQ(condensed_solver(ca).barrier_solver().settings().relative_kappa, 3e-4);
  testing::ParsedSettings stagewise(
      "tuning = \"slides\"\nformulation = \"stagewise\"\nstagewise_kappa = 2e-3\n");
  auto b = make_controller("lpv-mpc", f.context, &stagewise.table);
  const auto& cb = dynamic_cast<const LpvMpc&>(*b);
  EXPECT_FALSE(cb.condensed());
  EXPECT_DOUBLE_EQ(stagewise_solver(cb).fmpc().settings().kappa, 2e-3);
  auto message = [&](const std::string& text) -> std::string {
    testing::ParsedSettings t(text);
    try {
      make_controller("lpv-mpc", f.context, &t.table);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  const std::string wrong_for_stagewise =
      message("tuning = \"slides\"\nformulation = \"stagewise\"\nkappa = 1e-3\n");
  EXPECT_NE(wrong_for_stagewise.find("settings.toml"), std::string::npos) << wrong_for_stagewise;
  EXPECT_NE(wrong_for_stagewise.find("stagewise_kappa"), std::string::npos) << wrong_for_stagewise;
  const std::string wrong_for_condensed = message("stagewise_kappa = 1e-3\n");
  EXPECT_NE(wrong_for_condensed.find("stagewise_kappa"), std::string::npos) << wrong_for_condensed;
}

TEST(MpcFactory, RejectsBadSettingsWithFileAndKey) {
  SedanFixture f;
  auto expect_message = [&](const char* name, const std::string& text, const std::string& key) {
    testing::ParsedSettings t(text);
    try {
      make_controller(name, f.context, &t.table);
      ADD_FAILURE() << "accepted " << text;
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("settings.toml"), std::string::npos) << what;
      EXPECT_NE(what.find(key), std::string::npos) << what;
    }
  };
  expect_message("lpv-mpc", "horizon = 0\n", "horizon");
  expect_message("lpv-mpc", "input_weight = 0.0\n", "input_weight");
  expect_message("lpv-mpc", "reference_damping = 1.0\n", "reference_damping");
  expect_message("lpv-mpc", "preview_noise = -0.001\n", "preview_noise");
  expect_message("lpv-mpc", "reference_damping = -0.5\n", "reference_damping");
  expect_message("lpv-mpc", "tuning = \"sport\"\n", "tuning");
  expect_message("lpv-mpc", "roll_max = -1\n", "roll_max");
  expect_message("lpv-mpc", "newton_steps = 0\n", "newton_steps");
  expect_message("lpv-mpc", "kappa = -1\n", "kappa");
  expect_message("lpv-mpc", "gap_fraction = -0.1\n", "gap_fraction");
  expect_message("lpv-mpc", "dump_steps = [-1]\n", "dump_steps");
  expect_message("lpv-mpc", "horizon = \"ten\"\n", "horizon");
  expect_message("lpv-mpc", "no_such_key = 1\n", "no_such_key");
  expect_message("lpv-mpc", "formulation = \"dense\"\n", "formulation");
  expect_message("clipped-mpc", "heave_acceleration_max = 0\n", "heave_acceleration_max");
  expect_message("clipped-mpc", "scheduling = \"predicted\"\n", "scheduling");
  expect_message("lpv-mpc-exact", "tolerance = 0\n", "tolerance");
  expect_message("optimal-mpc", "max_iterations = 0\n", "max_iterations");
  expect_message("optimal-mpc", "reference_deflection_rate = -0.1\n", "reference_deflection_rate");
}

}  // namespace
}  // namespace semiactive::control
