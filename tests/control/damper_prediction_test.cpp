// The damper in the prediction: the valve's lag and the ER damper's force law (damper_prediction.hpp),
// checked against their definitions and against the plant's damper models.
#include "semiactive/control/damper_prediction.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "../support/allocation_counter.hpp"
#include "mpc_test_support.hpp"
#include "semiactive/control/lpv_mpc.hpp"
#include "semiactive/model/wk_weighting.hpp"
#include "semiactive/solver/ocp_qp_solution.hpp"

namespace semiactive::control {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using testing::identify_quadratic;
using testing::qp_objective;
using testing::SedanFixture;

DamperPrediction lagged(double tau) {
  DamperPrediction d;
  d.time_constant = tau;
  return d;
}

DamperPrediction er_damper(double tau) {
  DamperPrediction d = lagged(tau);
  d.law = DamperForceLaw::er;
  d.er.k0 = 2000.0;  // every term of the force law on, so each is checked
  return d;
}

/// The cost of the prediction written from its definition: the car with the damping c_lin in A and the
/// force phi (c(t) - c_lin), the valve c_dot = (c_cmd - c) / tau integrated with the car by RK4 at
/// Ts / 400, the squared heave acceleration and tyre loads by Simpson's rule over every period, the
/// positions at the period ends. No matrix of the prediction model is used. With comfort_weighting = "wk"
/// the comfort term is the mean square of the W_k shaping filter's output, the filter driven by the
/// acceleration and integrated with the car from the state filter0.
double cost_by_definition(const model::FullCarModel& car, const DamperPrediction& damper,
                          const MpcCostSettings& s, double ts, const model::StateVector& x0,
                          const model::CornerVector& valve0, const model::CornerVector& filter0,
                          const model::CornerVector& w, const model::CornerVector& phi, const VectorXd& U) {
  const bool wk = s.comfort_weighting == ComfortWeighting::wk;
  const model::WkStateSpace filter = model::wk_shaping_filter();
  model::VehicleParameters p = car.parameters();
  const model::DampingBounds bounds = model::DampingBounds::of(p);
  const model::CornerVector c_lin = damper.linear_damping(bounds);
  for (model::AxleParameters* axle : {&p.front, &p.rear}) {
    axle->nominal_damping = c_lin(0) == c_lin(3) ? c_lin(0) : axle->nominal_damping;
    axle->spring_stiffness += damper.added_stiffness();
  }
  const model::FullCarModel lin(p);
  const model::OutputMap z = lin.performance_outputs();
  const int a = z.row("heave_acceleration");
  const double range = p.damper.c_max - p.damper.c_min;
  const model::CornerValues load = p.static_tyre_load();
  constexpr int kIntervals = 400;
  const double dt = ts / kIntervals;
  using Extended = Eigen::Matrix<double, model::kStates + 8, 1>;  // [x; c; W_k filter]
  Extended e;
  e << x0, valve0, filter0;
  double J = 0.0;
  for (int j = 0; j < s.horizon; ++j) {
    // The QP's origin: the nominal damping, or the reference the settings name.
    const model::CornerVector origin =
        s.reference_damping < 0.0
            ? bounds.nominal
            : model::CornerVector::Constant(p.damper.c_min + s.reference_damping * range);
    const model::CornerVector dc = U.segment<4>(4 * j), command = origin + dc;
    auto force_of = [&](const Extended& y) -> model::CornerVector {
      return phi.cwiseProduct(y.segment<4>(model::kStates) - c_lin);
    };
    auto acceleration = [&](const Extended& y) {
      return (z.C.row(a) * y.head<model::kStates>() + z.D2.row(a) * force_of(y) + z.D1.row(a) * w)(0);
    };
    auto rate = [&](const Extended& y) -> Extended {
      Extended d;
      d.head<model::kStates>() = lin.A() * y.head<model::kStates>() + lin.B2() * force_of(y) + lin.B1() * w;
      d.segment<4>(model::kStates) = (command - y.segment<4>(model::kStates)) / damper.time_constant;
      d.tail<4>() = filter.A * y.tail<4>() + filter.b * acceleration(y);
      return d;
    };
    auto comfort = [&](const Extended& y) { return wk ? (filter.c * y.tail<4>())(0) : acceleration(y); };
    double sum = 0.0, tyre = 0.0;
    for (int i = 0; i <= kIntervals; ++i) {
      const double weight = (i == 0 || i == kIntervals) ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0);
      const model::StateVector x = e.head<model::kStates>();
      sum += weight * std::pow(comfort(e), 2);
      for (int k = 0; k < 4; ++k)
        tyre += weight * std::pow(p.axle(k).tyre_stiffness * (w(k) - x(model::state::wheel_fl + k)) /
                                      load[static_cast<std::size_t>(k)],
                                  2);
      if (i == kIntervals) break;
      const Extended k1 = rate(e), k2 = rate(e + dt / 2 * k1), k3 = rate(e + dt / 2 * k2),
                     k4 = rate(e + dt * k3);
      e += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    const model::StateVector x = e.head<model::kStates>();
    const model::CornerVector def = lin.deflection(x);
    J += s.heave_acceleration_weight * sum * dt / 3.0 / ts / std::pow(s.heave_acceleration_max, 2) +
         s.tyre_load_weight * tyre * dt / 3.0 / ts +
         s.roll_weight * std::pow(x(model::state::roll) / s.roll_max, 2) +
         s.heave_weight * std::pow(x(model::state::heave) / s.heave_max, 2) +
         s.pitch_weight * std::pow(x(model::state::pitch) / s.pitch_max, 2) +
         s.travel_weight * (def / s.travel_max).squaredNorm() + s.input_weight * (dc / range).squaredNorm();
  }
  return J;
}

MpcCostSettings every_term() {
  MpcCostSettings s = testing::slides_cost();
  s.horizon = 3;
  s.pitch_weight = 0.3;
  s.travel_weight = 0.2;
  s.tyre_load_weight = 0.5;
  return s;
}

void expect_cost_is_its_definition(const DamperPrediction& damper, ComfortWeighting weighting,
                                   double reference_damping = -1.0) {
  SedanFixture f;
  MpcCostSettings s = every_term();
  s.comfort_weighting = weighting;
  s.reference_damping = reference_damping;
  const bool wk = weighting == ComfortWeighting::wk;
  const MpcPredictionModel m(f.car, f.discrete, s, damper);
  ASSERT_EQ(m.states(), model::kStates + 4 + (wk ? 4 : 0));
  const model::StateVector x = f.passive_state_after_step(40);
  const model::CornerVector w = f.step_road();
  model::CornerVector phi;
  ASSERT_TRUE(m.scheduling(x, phi));
  ASSERT_GT(phi.cwiseAbs().minCoeff(), 0.0);
  const model::CornerVector valve(900.0, 2500.0, 1500.0, 3100.0);  // the damping in force now [N s/m]
  const model::CornerVector filter =
      wk ? model::CornerVector(1e-3, -2e-2, 3e-4, 1e-2) : model::CornerVector::Zero();  // W_k filter now
  VectorXd s0(m.states());
  m.prediction_state(x, valve, filter, phi, s0);
  solver::OcpQp qp = m.make_qp();
  m.update(qp, s0, w, phi);
  const int n = m.variables();
  MatrixXd h_def, h_qp, h_cond(n, n);
  VectorXd g_def, g_qp, g_cond(n);
  identify_quadratic(
      [&](const VectorXd& U) {
        return cost_by_definition(f.car, damper, s, f.discrete.ts, x, valve, filter, w, phi, U);
      },
      n, 100.0, h_def, g_def);
  identify_quadratic([&](const VectorXd& U) { return qp_objective(qp, U); }, n, 100.0, h_qp, g_qp);
  m.condense(s0, w, phi, h_cond, g_cond);
  const double hs = h_def.cwiseAbs().maxCoeff(), gs = g_def.cwiseAbs().maxCoeff();
  ASSERT_GT(hs, 0.0);
  ASSERT_GT(gs, 0.0);
  EXPECT_LT((h_qp - h_def).cwiseAbs().maxCoeff(), 1e-6 * hs);
  EXPECT_LT((g_qp - g_def).cwiseAbs().maxCoeff(), 1e-6 * gs);
  EXPECT_LT((h_cond - h_def).cwiseAbs().maxCoeff(), 1e-6 * hs);
  EXPECT_LT((g_cond - g_def).cwiseAbs().maxCoeff(), 1e-6 * gs);
  if (!wk) return;
  // The filter's state at the end of the first period, as the law carries it to the next step.
  const VectorXd U = VectorXd::Constant(n, 150.0);
  model::CornerVector next = filter;
  m.advance_comfort_filter(s0, phi, U.head<4>(), w, next);
  solver::OcpQpSolution plan(qp.dims);
  plan.x[0] = qp.x0;
  plan.u[0] = U.head<4>();
  const VectorXd s1 = qp.A[0] * plan.x[0] + qp.B[0] * plan.u[0] + qp.b[0];
  EXPECT_TRUE(next.isApprox(s1.tail<4>(), 1e-12));
}

TEST(DamperPrediction, LaggedValveCostEqualsTheQuadratureOfTheCarWithItsValve) {
  expect_cost_is_its_definition(lagged(0.01), ComfortWeighting::flat);
}

TEST(DamperPrediction, ErDamperCostEqualsTheQuadratureOfTheCarWithItsValve) {
  expect_cost_is_its_definition(er_damper(0.015), ComfortWeighting::flat);
}

TEST(DamperPrediction, AReferenceDampingIsTheOriginOfTheInputsAndOfTheirWeight) {
  // The commands are the reference plus the QP's inputs, and the input weight pulls them to it: the car
  // integrated with those commands gives the QP's cost, on both force laws.
  expect_cost_is_its_definition(lagged(0.01), ComfortWeighting::flat, 0.8);
  expect_cost_is_its_definition(er_damper(0.015), ComfortWeighting::flat, 0.5);
}

TEST(DamperPrediction, WkWeightedCostEqualsTheQuadratureOfTheFilteredAcceleration) {
  expect_cost_is_its_definition(lagged(0.01), ComfortWeighting::wk);
  expect_cost_is_its_definition(er_damper(0.01), ComfortWeighting::wk);
}

TEST(DamperPrediction, ErAuthorityGivesThePlantsForceLaw) {
  // F = c0 v + k0 z + f_c d tanh(c1 v + k1 z) with d = (c - c0) / g_ref is c0 v + k0 z + (c - c0) phi.
  const DamperPrediction d = er_damper(0.01);
  const double g_ref = d.er.gain_at_reference();
  for (double v : {-0.8, -0.12, -0.01, 0.003, 0.05, 0.4}) {
    for (double z : {-0.02, 0.0, 0.01}) {
      const double phi = d.authority(z, v);
      if (phi == 0.0) continue;  // no authority where the tanh opposes the rate
      for (double c : {300.0, 1290.0, 4000.0}) {
        const double duty = (c - d.er.c0) / g_ref;
        const double expected = d.er.force(duty, z, v);
        // Where the plant projects a pushing force to 0 (its spring k0 z against the rate) the prediction
        // keeps the linear law: only the unprojected force is the same.
        if (expected == 0.0 && v != 0.0) continue;
        EXPECT_NEAR(d.er.c0 * v + d.er.k0 * z + (c - d.er.c0) * phi, expected,
                    1e-9 * (std::fabs(expected) + 1.0))
            << "v " << v << " z " << z << " c " << c;
      }
    }
  }
  // Dissipative by construction: phi has the rate's sign, or is 0.
  for (double v = -1.0; v <= 1.0; v += 0.01)
    for (double z = -0.05; z <= 0.05; z += 0.01) EXPECT_GE(d.authority(z, v) * v, 0.0);
}

TEST(DamperPrediction, ValveModelIsTheFirstOrderLagOverAPeriod) {
  SedanFixture f;
  const MpcPredictionModel m(f.car, f.discrete, testing::slides_cost(), lagged(0.01));
  model::CornerVector valve(300.0, 1000.0, 2000.0, 4000.0);
  const model::CornerVector command(4000.0, 300.0, 2000.0, 1000.0);
  const model::CornerVector start = valve;
  m.advance_valve(valve, command);
  // c(Ts) = u + (c(0) - u) exp(-Ts / tau), Ts / tau = 0.5.
  for (int c = 0; c < 4; ++c)
    EXPECT_NEAR(valve(c), command(c) + (start(c) - command(c)) * std::exp(-0.5), 1e-9);
  const MpcPredictionModel ideal(f.car, f.discrete, testing::slides_cost(), DamperPrediction{});
  ideal.advance_valve(valve, command);
  EXPECT_EQ(valve, command);
  EXPECT_EQ(ideal.states(), model::kStates);
}

TEST(DamperPrediction, LpvMpcKnowsTheDampingItsValveGives) {
  SedanFixture f;
  LpvMpcSettings s = testing::slides_lpv_mpc();
  s.cost = tuning_preset("balanced", f.car.parameters());
  s.damper = lagged(0.01);
  LpvMpc mpc(f.car, f.discrete, s);
  const model::CornerVector w = f.step_road(0.03);
  // The valve starts at the car's nominal damping, which is also the linear law's c_lin (the preset's
  // reference damping is the QP's origin, not the damping in force).
  const model::CornerVector c_lin = model::DampingBounds::of(f.car.parameters()).nominal;
  model::CornerVector valve = c_lin;
  const double a = std::exp(-f.discrete.ts / 0.01);
  for (int k = 1; k < 40; ++k) {
    const model::StateVector x = f.passive_state_after_step(k, 0.03);
    const DampingCommand c = mpc.compute({0.0, nullptr, &x, &w});
    ASSERT_FALSE(c.fallback);
    // The prediction started from the damping in force before this command: under the preset's moving
    // schedule the damping itself beyond c_lin (frozen: its force f = phi (c - c_lin)).
    ASSERT_TRUE(mpc.prediction().moving_valve());
    EXPECT_TRUE(mpc.prediction_state().segment<4>(model::kStates).isApprox(valve - c_lin, 1e-12));
    valve = a * valve + (1.0 - a) * c.damping;
    EXPECT_TRUE(mpc.damping_in_force().isApprox(valve, 1e-12));
  }
}

TEST(DamperPrediction, ComputeDoesNotAllocateWithTheValveAndTheErLaw) {
  SedanFixture f;
  for (const DamperPrediction& d : {lagged(0.01), er_damper(0.01)}) {
    for (LpvMpcMethod method : {LpvMpcMethod::condensed, LpvMpcMethod::stagewise, LpvMpcMethod::accurate}) {
      LpvMpcSettings s = testing::slides_lpv_mpc();
      s.damper = d;
      s.method = method;
      s.cost.scheduling = d.law == DamperForceLaw::er ? MpcScheduling::predicted : MpcScheduling::frozen;
      s.cost.comfort_weighting = d.law == DamperForceLaw::er ? ComfortWeighting::wk : ComfortWeighting::flat;
      LpvMpc mpc(f.car, f.discrete, s);
      const model::CornerVector w = f.step_road(0.03);
      std::vector<model::StateVector> xs;
      for (int k = 1; k < 20; ++k) xs.push_back(f.passive_state_after_step(k, 0.03));
      testing::AllocationCounter counter;
      for (const model::StateVector& x : xs) {
        const DampingCommand c = mpc.compute({0.0, nullptr, &x, &w});
        EXPECT_TRUE(c.damping.allFinite());
      }
      EXPECT_EQ(counter.allocations(), 0u);
    }
  }
}

std::string factory_error(const std::string& text, const realtime_catalogue::ControllerContext& context) {
  testing::ParsedSettings p(text);
  try {
    catalogue::make_controller("lpv-mpc", context, &p.table);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(DamperPrediction, DamperModelKeyIsCheckedAndNamed) {
  SedanFixture f;
  // No ER damper in the car (the C interface's context): "er" cannot be predicted.
  const std::string er = factory_error("damper_model = \"er\"\n", f.context);
  EXPECT_NE(er.find("settings.toml"), std::string::npos) << er;
  EXPECT_NE(er.find("damper_model"), std::string::npos) << er;
  EXPECT_NE(er.find("has none"), std::string::npos) << er;
  const std::string bad = factory_error("damper_model = \"magic\"\n", f.context);
  EXPECT_NE(bad.find("damper_model"), std::string::npos) << bad;
  EXPECT_NE(bad.find("\"lagged\""), std::string::npos) << bad;
  // With the plant's ER damper in the context, the default predicts it.
  realtime_catalogue::ControllerContext with_er = f.context;
  with_er.damper = er_damper(0.01);
  auto law = catalogue::make_controller("lpv-mpc", with_er, nullptr);
  const auto* mpc = dynamic_cast<const LpvMpc*>(law.get());
  ASSERT_NE(mpc, nullptr);
  EXPECT_EQ(mpc->settings().damper.law, DamperForceLaw::er);
  EXPECT_EQ(mpc->prediction().states(), model::kStates + 4);
  EXPECT_EQ(factory_error("damper_model = \"er\"\n", with_er), "");
}

}  // namespace
}  // namespace semiactive::control

namespace semiactive::control {
namespace {

TEST(PredictedScheduling, CondensedQpUnderAMovingScheduleIsTheStagewiseQp) {
  // Each period's authority phi_j in the stage-wise QP (B_j = Bv diag phi_j, ...) and in the condensed
  // block moves: the same quadratic in the moves, with blocking, the valve and the ER law.
  SedanFixture f;
  MpcCostSettings s = every_term();
  s.horizon = 6;
  s.input_blocks = 3;
  s.scheduling = MpcScheduling::predicted;
  const MpcPredictionModel m(f.car, f.discrete, s, er_damper(0.01));
  const model::StateVector x = f.passive_state_after_step(40);
  RoadSequence road(4, s.horizon);
  SchedulingSequence phi(4, s.horizon);
  for (int j = 0; j < s.horizon; ++j) {
    road.col(j) = f.step_road() * (1.0 + 0.2 * j);
    phi.col(j) = model::CornerVector(0.05, -0.1, 0.12, 0.02) * std::cos(0.7 * j) +
                 model::CornerVector::Constant(0.01 * j);
  }
  VectorXd s0(m.states());
  m.prediction_state(x, model::CornerVector(900.0, 2500.0, 1500.0, 3100.0), model::CornerVector::Zero(),
                     phi.col(0), s0);
  solver::OcpQp qp = m.make_qp();
  m.update(qp, s0, road, phi);
  const std::vector<int>& lengths = m.block_lengths();
  auto expand = [&](const VectorXd& U) {
    VectorXd full(4 * s.horizon);
    for (int b = 0, p = 0; b < m.blocks(); ++b)
      for (int l = 0; l < lengths[static_cast<std::size_t>(b)]; ++l, ++p)
        full.segment<4>(4 * p) = U.segment<4>(4 * b);
    return full;
  };
  const int n = m.variables();
  MatrixXd h_qp, h_cond(n, n);
  VectorXd g_qp, g_cond(n);
  identify_quadratic([&](const VectorXd& U) { return qp_objective(qp, expand(U)); }, n, 100.0, h_qp, g_qp);
  MpcPredictionModel::CondenseWorkspace work = m.make_condense_workspace();
  m.condense(s0, road, phi, h_cond, g_cond, work);
  EXPECT_LT((h_cond - h_qp).cwiseAbs().maxCoeff(), 1e-6 * h_qp.cwiseAbs().maxCoeff());
  EXPECT_LT((g_cond - g_qp).cwiseAbs().maxCoeff(), 1e-6 * g_qp.cwiseAbs().maxCoeff());
  // Frozen: the moving-schedule condensing with equal columns is the held one.
  MpcCostSettings frozen = s;
  frozen.scheduling = MpcScheduling::frozen;
  const MpcPredictionModel mf(f.car, f.discrete, frozen, er_damper(0.01));
  MpcCostSettings moving = frozen;
  moving.scheduling = MpcScheduling::predicted;
  const MpcPredictionModel mp(f.car, f.discrete, moving, er_damper(0.01));
  SchedulingSequence held = phi.col(2).replicate(1, s.horizon);
  MatrixXd hf(n, n), hp(n, n);
  VectorXd gf(n), gp(n), sf(m.states()), sp(m.states());
  const model::CornerVector valve(900.0, 2500.0, 1500.0, 3100.0);
  mf.prediction_state(x, valve, model::CornerVector::Zero(), held.col(0), sf);
  mp.prediction_state(x, valve, model::CornerVector::Zero(), held.col(0), sp);
  MpcPredictionModel::CondenseWorkspace wf = mf.make_condense_workspace(), wp = mp.make_condense_workspace();
  mf.condense(sf, road, held, hf, gf, wf);
  mp.condense(sp, road, held, hp, gp, wp);
  // The frozen form lags the force (exact while phi holds), the moving one the damping with the car
  // seeing each period's mean of it: the same within that approximation.
  EXPECT_LT((hf - hp).cwiseAbs().maxCoeff(), 0.03 * hf.cwiseAbs().maxCoeff());
  EXPECT_LT((gf - gp).cwiseAbs().maxCoeff(), 0.03 * gf.cwiseAbs().maxCoeff());
}

TEST(PredictedScheduling, TheValveLagsTheDampingWhoseForceTurnsWithTheRate) {
  // Against the car integrated finely (RK4, 200 steps a period) with the force phi_k d(t) of each period,
  // d_dot = (u_k + c_nom - c_lin - d) / tau: the moving schedule's prediction (the stage-wise QP's A_k,
  // B_k, b_k) follows it where the frozen form's lag on the force, f_dot = (phi_k (u_k + ...) - f) / tau,
  // does not: at each sign change of phi the real force turns at once.
  SedanFixture f;
  MpcCostSettings s = tuning_preset("balanced", f.car.parameters());
  s.horizon = 12;
  s.input_blocks = 0;
  s.scheduling = MpcScheduling::predicted;
  const double tau = 0.01;
  const MpcPredictionModel m(f.car, f.discrete, s, lagged(tau));
  MpcCostSettings frozen_settings = s;
  frozen_settings.scheduling = MpcScheduling::frozen;
  const MpcPredictionModel frozen(f.car, f.discrete, frozen_settings, lagged(tau));
  const int n = s.horizon;
  SchedulingSequence phi(4, n);
  RoadSequence road(4, n);
  VectorXd moves(4 * n);
  for (int k = 0; k < n; ++k) {
    phi.col(k) = 0.3 * model::CornerVector(std::cos(0.9 * k), -std::cos(1.1 * k), std::sin(0.8 * k + 0.4),
                                           std::cos(1.3 * k + 1.0));
    road.col(k) = f.step_road(0.01 * (1.0 + 0.1 * k));
    moves.segment<4>(4 * k) = model::CornerVector(800.0, -600.0, 1200.0, -300.0) * std::sin(0.5 * k + 0.3);
  }
  const model::StateVector x0 = f.passive_state_after_step(25);
  const model::CornerVector valve(2200.0, 1400.0, 2600.0, 1800.0);
  const model::CornerVector c_lin = model::DampingBounds::of(f.car.parameters()).nominal;
  const model::CornerVector offset = m.bounds().nominal - c_lin;
  // The reference: the car's A (damping c_lin) and B2 with the force phi_k d(t).
  const model::FullCarModel& car = m.car();
  model::StateVector x = x0;
  model::CornerVector d = valve - c_lin;
  constexpr int kSub = 200;
  const double h = f.discrete.ts / kSub;
  std::vector<model::StateVector> truth;
  for (int k = 0; k < n; ++k) {
    const model::CornerVector target = moves.segment<4>(4 * k) + offset, p = phi.col(k), w = road.col(k);
    auto rhs = [&](const model::StateVector& xs, const model::CornerVector& ds, model::StateVector& dx,
                   model::CornerVector& dd) {
      dx = car.A() * xs + car.B2() * p.cwiseProduct(ds) + car.B1() * w;
      dd = (target - ds) / tau;
    };
    for (int i = 0; i < kSub; ++i) {
      model::StateVector k1, k2, k3, k4;
      model::CornerVector l1, l2, l3, l4;
      rhs(x, d, k1, l1);
      rhs(x + 0.5 * h * k1, d + 0.5 * h * l1, k2, l2);
      rhs(x + 0.5 * h * k2, d + 0.5 * h * l2, k3, l3);
      rhs(x + h * k3, d + h * l3, k4, l4);
      x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
      d += h / 6.0 * (l1 + 2.0 * l2 + 2.0 * l3 + l4);
    }
    truth.push_back(x);
  }
  auto worst_error = [&](const MpcPredictionModel& model, bool per_period_phi) {
    VectorXd s0(model.states());
    model.prediction_state(x0, valve, model::CornerVector::Zero(), phi.col(0), s0);
    solver::OcpQp qp = model.make_qp();
    if (per_period_phi) model.update(qp, s0, road, phi);
    VectorXd state = s0;
    double worst = 0.0, scale = 0.0;
    for (int k = 0; k < n; ++k) {
      if (!per_period_phi) {
        // The force-lag prediction with the authority of period k: A and the force input v = phi_k (u + off).
        state = model.state_transition() * state +
                model.force_input() * phi.col(k).cwiseProduct(moves.segment<4>(4 * k) + offset) +
                model.road_input() * road.col(k);
      } else {
        state = qp.A[k] * state + qp.B[k] * moves.segment<4>(4 * k) + qp.b[k];
      }
      const model::StateVector error = state.head<model::kStates>() - truth[static_cast<std::size_t>(k)];
      worst = std::max(worst, error.cwiseAbs().maxCoeff());
      scale = std::max(scale, (truth[static_cast<std::size_t>(k)] - x0).cwiseAbs().maxCoeff());
    }
    return worst / scale;
  };
  const double moving = worst_error(m, true), force_lag = worst_error(frozen, false);
  EXPECT_LT(moving, 0.005) << force_lag;  // measured 0.0014 against 0.11
  EXPECT_GT(force_lag, 20.0 * moving);
}

TEST(PredictedScheduling, ScheduleFollowsTheTrajectoryOfTheShiftedPlan) {
  SedanFixture f;
  MpcCostSettings s = tuning_preset("balanced", f.car.parameters());
  s.scheduling = MpcScheduling::predicted;
  const MpcPredictionModel m(f.car, f.discrete, s, lagged(0.01));
  const model::StateVector x = f.passive_state_after_step(30);
  const model::CornerVector w = f.step_road();
  const RoadSequence road = w.replicate(1, s.horizon);
  model::CornerVector phi0;
  m.scheduling(x, phi0);
  VectorXd s0(m.states());
  m.prediction_state(x, m.bounds().nominal, model::CornerVector::Zero(), phi0, s0);
  VectorXd plan = VectorXd::Zero(m.variables());
  for (int i = 0; i < plan.size(); ++i) plan(i) = 300.0 * std::sin(0.3 * i);
  SchedulingSequence phi(4, s.horizon);
  VectorXd a(m.states()), b(m.states());
  m.schedule_along_plan(s0, plan, road, phi, a, b);
  EXPECT_TRUE(phi.col(0).isApprox(phi0));
  // Independently: the shifted plan per period, the prediction stepped through the stage-wise QP's
  // matrices under the schedule found (the valve's lag on the damping, moving_valve()).
  ASSERT_TRUE(m.moving_valve());
  solver::OcpQp qp = m.make_qp();
  m.update(qp, s0, road, phi);
  std::vector<model::CornerVector> moves;
  for (int blk = 0; blk < m.blocks(); ++blk)
    for (int l = 0; l < m.block_lengths()[static_cast<std::size_t>(blk)]; ++l)
      moves.push_back(plan.segment<4>(4 * blk));
  VectorXd state = s0;
  for (int j = 0; j < s.horizon; ++j) {
    model::CornerVector expected;
    m.scheduling(model::StateVector(state.head<model::kStates>()), expected);
    EXPECT_TRUE(phi.col(j).isApprox(expected, 1e-12)) << j;
    const model::CornerVector move =
        moves[std::min<std::size_t>(static_cast<std::size_t>(j + 1), moves.size() - 1)];
    state = qp.A[static_cast<std::size_t>(j)] * state + qp.B[static_cast<std::size_t>(j)] * move +
            qp.b[static_cast<std::size_t>(j)];
  }
}

}  // namespace
}  // namespace semiactive::control

namespace semiactive::control {
namespace {

TEST(TuningPreset, AttitudesAreScaledByTheTravelTheyTakeOnEachCar) {
  SedanFixture f;
  model::VehicleParameters big = f.car.parameters();
  big.tf *= 1.5;
  big.tr *= 1.5;
  big.lf *= 1.2;
  big.lr *= 1.2;
  big.damper.travel_limit *= 2.0;
  for (const char* name : {"comfort", "balanced", "handling", "grip", "firm"}) {
    const MpcCostSettings a = tuning_preset(name, f.car.parameters()), b = tuning_preset(name, big);
    const model::VehicleParameters& p = f.car.parameters();
    // A quarter of the travel at the corners: heave, roll about the half track, pitch about half the
    // wheelbase.
    EXPECT_DOUBLE_EQ(a.heave_max, 0.25 * p.damper.travel_limit) << name;
    EXPECT_DOUBLE_EQ(a.roll_max * 0.5 * (p.tf + p.tr), a.heave_max) << name;
    EXPECT_DOUBLE_EQ(a.pitch_max * 0.5 * p.wheelbase(), a.heave_max) << name;
    EXPECT_DOUBLE_EQ(b.heave_max, 2.0 * a.heave_max) << name;
    EXPECT_NEAR(b.roll_max, a.roll_max * 2.0 / 1.5, 1e-15) << name;
    EXPECT_NEAR(b.pitch_max, a.pitch_max * 2.0 / 1.2, 1e-15) << name;
    EXPECT_DOUBLE_EQ(b.travel_max, big.damper.travel_limit) << name;
    // The weights themselves are the preset's, the same on every car.
    EXPECT_EQ(a.roll_weight, b.roll_weight);
    EXPECT_EQ(a.tyre_load_weight, b.tyre_load_weight);
    EXPECT_EQ(a.reference_damping, b.reference_damping);
  }
  // The slides' preset keeps the source study's maxima.
  EXPECT_DOUBLE_EQ(tuning_preset("slides", big).roll_max, testing::slides_cost().roll_max);
}

}  // namespace
}  // namespace semiactive::control
