#include "semiactive/control/mpc_prediction_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

#include "mpc_test_support.hpp"
#include "semiactive/solver/ocp_qp_solution.hpp"

namespace semiactive::control {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using testing::identify_quadratic;
using testing::qp_objective;

MpcCostSettings small_case() {
  MpcCostSettings s = testing::slides_cost();
  s.acceleration_cost = AccelerationCost::sampled;  // the definition below samples the acceleration
  s.horizon = 3;
  s.pitch_weight = 0.3;  // every optional term on, so each is checked
  s.travel_weight = 0.2;
  return s;
}

/// The cost written straight from its definition (docs/mpc.md), by simulation: no matrices of the
/// controller are used, only the car's continuous heave-acceleration row and the discrete model.
double cost_by_definition(const model::FullCarModel& car, const model::DiscreteModel& d,
                          const MpcCostSettings& s, const model::StateVector& x0,
                          const model::CornerVector& w, const model::CornerVector& rho, const VectorXd& U) {
  const model::OutputMap z = car.performance_outputs();
  const int a = z.row("heave_acceleration");
  const double range = car.parameters().damper.c_max - car.parameters().damper.c_min;
  model::StateVector x = x0;
  double J = 0.0;
  for (int j = 0; j < s.horizon; ++j) {
    const model::CornerVector dc = U.segment<4>(4 * j);
    const model::CornerVector u = rho.cwiseProduct(dc);  // force beyond nominal
    // heave acceleration over j -> j+1: caused by the input applied now (feedthrough)
    const double acc = (z.C.row(a) * x + z.D1.row(a) * w + z.D2.row(a) * u)(0);
    x = d.Ad * x + d.B1d * w + d.B2d * u;
    const model::CornerVector def = car.deflection(x);
    J += s.heave_acceleration_weight * std::pow(acc / s.heave_acceleration_max, 2) +
         s.roll_weight * std::pow(x(model::state::roll) / s.roll_max, 2) +
         s.heave_weight * std::pow(x(model::state::heave) / s.heave_max, 2) +
         s.pitch_weight * std::pow(x(model::state::pitch) / s.pitch_max, 2) +
         s.travel_weight * (def / s.travel_max).squaredNorm() + s.input_weight * (dc / range).squaredNorm();
  }
  return J;
}

/// The Hessian and gradient of the definition, of the stage-wise QP and of the condensed QP agree to 1e-6.
void expect_same_quadratic(const MatrixXd& h_def, const VectorXd& g_def, const MatrixXd& h_qp,
                           const VectorXd& g_qp, const MatrixXd& h_cond, const VectorXd& g_cond) {
  const double hs = h_def.cwiseAbs().maxCoeff(), gs = g_def.cwiseAbs().maxCoeff();
  ASSERT_GT(hs, 0.0);
  ASSERT_GT(gs, 0.0);
  EXPECT_LT((h_qp - h_def).cwiseAbs().maxCoeff(), 1e-6 * hs);
  EXPECT_LT((g_qp - g_def).cwiseAbs().maxCoeff(), 1e-6 * gs);
  EXPECT_LT((h_cond - h_def).cwiseAbs().maxCoeff(), 1e-6 * hs);
  EXPECT_LT((g_cond - g_def).cwiseAbs().maxCoeff(), 1e-6 * gs);
}

struct Case {
  testing::SedanFixture f;
  model::StateVector x = f.passive_state_after_step(40);
  model::CornerVector w = f.step_road();
  model::CornerVector rho = f.car.deflection_rate(x);
};

TEST(MpcPredictionModel, QpEqualsHandCondensedCostOnASmallCase) {
  Case c;
  const MpcCostSettings s = small_case();
  const MpcPredictionModel m(c.f.car, c.f.discrete, s);
  solver::OcpQp qp = m.make_qp();
  m.update(qp, c.x, c.w, c.rho);
  const int n = m.variables();
  ASSERT_EQ(n, 12);

  MatrixXd h_def, h_qp, h_cond(n, n);
  VectorXd g_def, g_qp, g_cond(n);
  const double step = 100.0;  // N s/m
  identify_quadratic(
      [&](const VectorXd& U) { return cost_by_definition(c.f.car, c.f.discrete, s, c.x, c.w, c.rho, U); }, n,
      step, h_def, g_def);
  identify_quadratic([&](const VectorXd& U) { return qp_objective(qp, U); }, n, step, h_qp, g_qp);
  m.condense(c.x, c.w, c.rho, h_cond, g_cond);

  // J = 1/2 U'HU + g'U + const in all three.
  expect_same_quadratic(h_def, g_def, h_qp, g_qp, h_cond, g_cond);

  // And the objective differs from the definition only by a constant (terms in x0 and w alone).
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> u(-800.0, 800.0);
  const double offset = qp_objective(qp, VectorXd::Zero(n)) -
                        cost_by_definition(c.f.car, c.f.discrete, s, c.x, c.w, c.rho, VectorXd::Zero(n));
  for (int trial = 0; trial < 5; ++trial) {
    VectorXd U(n);
    for (int i = 0; i < n; ++i) U(i) = u(gen);
    const double jd = cost_by_definition(c.f.car, c.f.discrete, s, c.x, c.w, c.rho, U);
    EXPECT_NEAR(qp_objective(qp, U) - jd, offset, 1e-9 * std::fabs(jd) + 1e-12);
  }
}

TEST(MpcPredictionModel, CurrentInputAccelerationGivesCrossTermAndInputHessian) {
  Case c;
  const MpcPredictionModel m(c.f.car, c.f.discrete, testing::slides_cost());
  solver::OcpQp qp = m.make_qp();
  m.update(qp, c.x, c.w, c.rho);
  const MatrixXd& M = m.acceleration_weight();  // on [x; v; w]
  const Eigen::Matrix4d D = c.rho.asDiagonal();
  const Eigen::Matrix4d mvv = M.block<4, 4>(model::kStates, model::kStates);
  const Eigen::Matrix<double, 4, model::kStates> mvx = M.block<4, model::kStates>(model::kStates, 0);
  ASSERT_GT(mvv.norm(), 0.0);
  for (int k = 0; k < m.horizon(); ++k) {
    EXPECT_TRUE(qp.S[k].isApprox(2.0 * D * mvx));
    EXPECT_TRUE((qp.R[k] - 2.0 * D * mvv * D).isApprox(2.0 * Eigen::Matrix4d(m.input_weight().asDiagonal())));
    EXPECT_TRUE(qp.B[k].isApprox(c.f.discrete.B2d * c.rho.asDiagonal()));
    EXPECT_TRUE(qp.A[k].isApprox(c.f.discrete.Ad));
    EXPECT_TRUE(qp.lbu[k].isApprox(m.lower()));
    EXPECT_TRUE(qp.ubu[k].isApprox(m.upper()));
  }
  EXPECT_TRUE(qp.x0.isApprox(c.x));
}

/// The integrated cost written from its definition: the continuous car simulated by RK4 at Ts / 400
/// with the held forces and road, the squared heave acceleration integrated by Simpson's rule over
/// every period; positions at the period ends from the same simulation. No matrix of the controller.
double integrated_cost_by_definition(const model::FullCarModel& car, const MpcCostSettings& s, double ts,
                                     const model::StateVector& x0, const RoadSequence& road,
                                     const model::CornerVector& rho, const VectorXd& U) {
  const model::OutputMap z = car.performance_outputs();
  const int a = z.row("heave_acceleration");
  const double range = car.parameters().damper.c_max - car.parameters().damper.c_min;
  const model::CornerValues static_load = car.parameters().static_tyre_load();
  constexpr int kIntervals = 400;
  const double dt = ts / kIntervals;
  model::StateVector x = x0;
  double J = 0.0;
  for (int j = 0; j < s.horizon; ++j) {
    const model::CornerVector dc = U.segment<4>(4 * j), v = rho.cwiseProduct(dc);
    const model::CornerVector w = road.col(j);
    auto f = [&](const model::StateVector& xs) -> model::StateVector {
      return car.A() * xs + car.B2() * v + car.B1() * w;
    };
    auto acc = [&](const model::StateVector& xs) {
      return (z.C.row(a) * xs + z.D2.row(a) * v + z.D1.row(a) * w)(0);
    };
    double sum = 0.0, tyre_sum = 0.0;
    for (int i = 0; i <= kIntervals; ++i) {
      const double weight = (i == 0 || i == kIntervals) ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0);
      sum += weight * std::pow(acc(x), 2);
      for (int k = 0; k < 4; ++k)
        tyre_sum += weight * std::pow(car.parameters().axle(k).tyre_stiffness *
                                          (w(k) - x(model::state::wheel_fl + k)) /
                                          static_load[static_cast<std::size_t>(k)],
                                      2);
      if (i == kIntervals) break;
      const model::StateVector k1 = f(x), k2 = f(x + dt / 2 * k1), k3 = f(x + dt / 2 * k2),
                               k4 = f(x + dt * k3);
      x += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    const double mean_square = sum * dt / 3.0 / ts;
    const double tyre_mean_square = tyre_sum * dt / 3.0 / ts;
    const model::CornerVector def = car.deflection(x);
    J += s.heave_acceleration_weight * mean_square / std::pow(s.heave_acceleration_max, 2) +
         s.tyre_load_weight * tyre_mean_square +
         s.roll_weight * std::pow(x(model::state::roll) / s.roll_max, 2) +
         s.heave_weight * std::pow(x(model::state::heave) / s.heave_max, 2) +
         s.pitch_weight * std::pow(x(model::state::pitch) / s.pitch_max, 2) +
         s.travel_weight * (def / s.travel_max).squaredNorm() + s.input_weight * (dc / range).squaredNorm();
  }
  return J;
}

TEST(MpcPredictionModel, IntegratedCostEqualsTheQuadratureOfTheContinuousAccelerationWithARoadSequence) {
  Case c;
  MpcCostSettings s = small_case();
  s.acceleration_cost = AccelerationCost::integrated;
  s.tyre_load_weight = 0.5;  // the road-holding term on, integrated too
  const MpcPredictionModel m(c.f.car, c.f.discrete, s);
  RoadSequence road(4, s.horizon);
  for (int j = 0; j < s.horizon; ++j)
    road.col(j) = c.w * (1.0 + 0.5 * j) + model::CornerVector(0.0, 0.002 * j, -0.001, 0.0);
  solver::OcpQp qp = m.make_qp();
  m.update(qp, c.x, road, c.rho);
  const int n = m.variables();
  MatrixXd h_def, h_qp, h_cond(n, n);
  VectorXd g_def, g_qp, g_cond(n);
  const double step = 100.0;
  identify_quadratic(
      [&](const VectorXd& U) {
        return integrated_cost_by_definition(c.f.car, s, c.f.discrete.ts, c.x, road, c.rho, U);
      },
      n, step, h_def, g_def);
  identify_quadratic([&](const VectorXd& U) { return qp_objective(qp, U); }, n, step, h_qp, g_qp);
  m.condense(c.x, road, c.rho, h_cond, g_cond);
  expect_same_quadratic(h_def, g_def, h_qp, g_qp, h_cond, g_cond);
  const double hs = h_def.cwiseAbs().maxCoeff();
  // The sampled cost is a different function: its Hessian differs from the integrated one.
  MpcCostSettings sampled = s;
  sampled.acceleration_cost = AccelerationCost::sampled;
  const MpcPredictionModel ms(c.f.car, c.f.discrete, sampled);
  MatrixXd h_s(n, n);
  VectorXd g_s(n);
  ms.condense(c.x, road, c.rho, h_s, g_s);
  EXPECT_GT((h_s - h_def).cwiseAbs().maxCoeff(), 1e-3 * hs);
}

TEST(MpcPredictionModel, BlockedMovesAreTheUnblockedProblemWithHeldInputs) {
  // With B blocks, the condensed QP is the unblocked one restricted to U_full = E U: H_b = E'HE, g_b = E'g.
  Case c;
  MpcCostSettings s = small_case();
  s.horizon = 12;
  const MpcPredictionModel full(c.f.car, c.f.discrete, s);
  s.input_blocks = 4;
  const MpcPredictionModel blocked(c.f.car, c.f.discrete, s);
  ASSERT_TRUE(blocked.blocked());
  const std::vector<int>& lengths = blocked.block_lengths();
  ASSERT_EQ(lengths.size(), 4u);
  EXPECT_EQ(lengths.front(), 1);
  MatrixXd E = MatrixXd::Zero(full.variables(), blocked.variables());
  for (int k = 0, b = 0, left = lengths[0]; k < s.horizon; ++k) {
    if (left == 0) left = lengths[static_cast<std::size_t>(++b)];
    --left;
    E.block<4, 4>(4 * k, 4 * b).setIdentity();
  }
  RoadSequence road = RoadSequence::Zero(4, s.horizon);
  for (int j = 0; j < s.horizon; ++j) road.col(j) = c.w * std::cos(0.3 * j);
  MatrixXd hf(full.variables(), full.variables()), hb(blocked.variables(), blocked.variables());
  VectorXd gf(full.variables()), gb(blocked.variables());
  full.condense(c.x, road, c.rho, hf, gf);
  blocked.condense(c.x, road, c.rho, hb, gb);
  const MatrixXd expected = E.transpose() * hf * E;
  EXPECT_LT((hb - expected).cwiseAbs().maxCoeff(), 1e-9 * expected.cwiseAbs().maxCoeff());
  EXPECT_LT((gb - E.transpose() * gf).cwiseAbs().maxCoeff(), 1e-9 * gf.cwiseAbs().maxCoeff());
  // A held road is the sequence of equal columns.
  RoadSequence held(4, s.horizon);
  held.colwise() = c.w;
  VectorXd g_held(blocked.variables()), g_seq(blocked.variables());
  blocked.condense(c.x, c.w, c.rho, hb, g_held);
  blocked.condense(c.x, held, c.rho, hb, g_seq);
  EXPECT_LT((g_held - g_seq).cwiseAbs().maxCoeff(), 1e-9 * g_seq.cwiseAbs().maxCoeff());
}

TEST(InputBlockLengths, CoverTheHorizonWithAOnePeriodFirstBlockAndGrowingOnes) {
  for (int n : {1, 5, 10, 40, 100, 200}) {
    for (int b : {1, 2, 5, 10, 20}) {
      const std::vector<int> l = input_block_lengths(n, b);
      ASSERT_EQ(static_cast<int>(l.size()), std::min(n, b)) << n << " " << b;
      int sum = 0;
      for (std::size_t i = 0; i < l.size(); ++i) {
        ASSERT_GE(l[i], 1);
        if (i > 0 && b < n) {
          ASSERT_GE(l[i], l[i - 1]) << n << " " << b;
        }
        sum += l[i];
      }
      EXPECT_EQ(sum, n);
      if (b > 1) {
        EXPECT_EQ(l.front(), 1) << n << " " << b;
      }
    }
  }
  EXPECT_THROW(input_block_lengths(0, 3), std::invalid_argument);
}

TEST(MpcPredictionModel, BoundsAreTheDampingRangeAroundNominal) {
  Case c;
  const MpcPredictionModel m(c.f.car, c.f.discrete, testing::slides_cost());
  const auto& p = c.f.car.parameters();
  EXPECT_DOUBLE_EQ(m.lower()(0), p.damper.c_min - p.front.nominal_damping);
  EXPECT_DOUBLE_EQ(m.upper()(3), p.damper.c_max - p.rear.nominal_damping);
  EXPECT_LT(m.lower().maxCoeff(), 0.0);
  EXPECT_GT(m.upper().minCoeff(), 0.0);
}

TEST(MpcPredictionModel, SchedulingIsTheSaturatedDeflectionRate) {
  Case c;
  MpcCostSettings s = testing::slides_cost();
  s.max_deflection_rate = 0.5;
  const MpcPredictionModel m(c.f.car, c.f.discrete, s);
  model::CornerVector rho;
  ASSERT_TRUE(m.scheduling(c.x, rho));
  EXPECT_TRUE(rho.isApprox(c.f.car.deflection_rate(c.x)));
  model::StateVector fast = 1e3 * c.x;
  ASSERT_TRUE(m.scheduling(fast, rho));
  EXPECT_LE(rho.cwiseAbs().maxCoeff(), 0.5);
  EXPECT_DOUBLE_EQ(rho.cwiseAbs().maxCoeff(), 0.5);
  model::StateVector bad = c.x;
  bad(9) = std::nan("");
  EXPECT_FALSE(m.scheduling(bad, rho));
  EXPECT_TRUE(rho.isZero());
}

TEST(MpcPredictionModel, RejectsBadSettings) {
  Case c;
  MpcCostSettings s = testing::slides_cost();
  s.input_weight = 0.0;
  EXPECT_THROW(MpcPredictionModel(c.f.car, c.f.discrete, s), std::invalid_argument);
  s = testing::slides_cost();
  s.roll_max = -1.0;
  EXPECT_THROW(MpcPredictionModel(c.f.car, c.f.discrete, s), std::invalid_argument);
  s = testing::slides_cost();
  s.horizon = 0;
  EXPECT_THROW(MpcPredictionModel(c.f.car, c.f.discrete, s), std::invalid_argument);
}

}  // namespace
}  // namespace semiactive::control
