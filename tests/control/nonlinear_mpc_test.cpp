// The nonlinear MPC's prediction against finite differences, its physics (rest, dissipation, the valve's
// lag, the integrator's convergence), and the law's real-time contract (admissible, allocation-free,
// fallback) and its settings' errors.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "../support/allocation_counter.hpp"
#include "mpc_test_support.hpp"
#include "semiactive/control/nonlinear_mpc.hpp"
#include "semiactive/control/nonlinear_prediction.hpp"

namespace semiactive::control {
namespace {

using testing::SedanFixture;

DamperPrediction linear_valve(double tau) {
  DamperPrediction d;
  d.time_constant = tau;
  return d;
}

DamperPrediction er_valve(double tau, double k0 = 2000.0) {
  DamperPrediction d = linear_valve(tau);
  d.law = DamperForceLaw::er;
  d.er.k0 = k0;  // every term of the force law on, so each is checked
  return d;
}

/// A state of the moving car (every deflection rate non-zero) with the valve part inside its range.
PredictionState moving_state(const SedanFixture& f, const DamperPrediction& d) {
  PredictionState X;
  X.head<model::kStates>() = f.passive_state_after_step(12, 0.03);
  X.tail<model::kCorners>() = d.law == DamperForceLaw::er
                                  ? model::CornerVector(0.2, 0.5, 0.7, 0.9)
                                  : model::CornerVector(900.0, 1500.0, 2200.0, 3100.0);
  return X;
}

/// Mechanical energy of the car over a flat road (x = deviation from rest): 1/2 v'M v + 1/2 q'K q [J].
double energy(const SedanFixture& f, const PredictionState& X) {
  const auto q = X.head<model::kPositions>();
  const auto v = X.segment<model::kPositions>(model::kPositions);
  return 0.5 * v.dot(f.car.mass_matrix() * v) + 0.5 * q.dot(f.car.stiffness_matrix() * q);
}

TEST(NonlinearPrediction, DerivativesMatchFiniteDifferences) {
  SedanFixture f;
  const model::DampingBounds bounds = model::DampingBounds::of(f.car.parameters());
  for (const DamperPrediction& d : {linear_valve(0.01), linear_valve(0.0), er_valve(0.01), er_valve(0.0)}) {
    for (int substeps : {1, 3}) {
      NonlinearPrediction p(f.car, bounds, d, f.discrete.ts, substeps);
      const PredictionState X = moving_state(f, d);
      const model::CornerVector u(1200.0, 2500.0, 800.0, 3000.0);
      const model::CornerVector w0(0.01, 0.0, 0.005, -0.002), w1(0.012, -0.001, 0.004, 0.0);
      PredictionState next;
      PeriodResiduals r;
      PeriodDerivatives D;
      p.period(X, u, w0, w1, next, r, &D);
      Eigen::Matrix<double, kPredictionStates + kPeriodResiduals, kPredictionStates + 4> numeric;
      for (int j = 0; j < kPredictionStates + 4; ++j) {
        PredictionState Xp = X, Xm = X;
        model::CornerVector up = u, um = u;
        const double h = j < kPredictionStates ? 1e-6 * std::max(1.0, std::abs(X(j))) : 1e-3;
        if (j < kPredictionStates) {
          Xp(j) += h;
          Xm(j) -= h;
        } else {
          up(j - kPredictionStates) += h;
          um(j - kPredictionStates) -= h;
        }
        PredictionState np, nm;
        PeriodResiduals rp, rm;
        p.period(Xp, up, w0, w1, np, rp);
        p.period(Xm, um, w0, w1, nm, rm);
        numeric.col(j).head<kPredictionStates>() = (np - nm) / (2 * h);
        numeric.col(j).tail<kPeriodResiduals>() = (rp - rm) / (2 * h);
      }
      Eigen::Matrix<double, kPredictionStates + kPeriodResiduals, kPredictionStates + 4> exact;
      exact.topLeftCorner<kPredictionStates, kPredictionStates>() = D.A;
      exact.topRightCorner<kPredictionStates, 4>() = D.B;
      exact.bottomRows<kPeriodResiduals>() = D.output;
      for (int j = 0; j < exact.cols(); ++j)
        EXPECT_LE((exact.col(j) - numeric.col(j)).norm(), 1e-5 * std::max(1.0, numeric.col(j).norm()))
            << "column " << j << ", law " << static_cast<int>(d.law) << ", tau " << d.time_constant
            << ", substeps " << substeps;
    }
  }
}

TEST(NonlinearPrediction, RestIsAFixedPointWhateverTheCommand) {
  SedanFixture f;
  const model::DampingBounds bounds = model::DampingBounds::of(f.car.parameters());
  for (const DamperPrediction& d : {linear_valve(0.01), er_valve(0.01, 0.0)}) {
    NonlinearPrediction p(f.car, bounds, d, f.discrete.ts, 2);
    PredictionState X = PredictionState::Zero(), next;
    X.tail<4>() = p.valve_target(bounds.nominal);
    PeriodResiduals r;
    p.period(X, model::CornerVector::Constant(bounds.c_max), model::CornerVector::Zero(),
             model::CornerVector::Zero(), next, r);
    EXPECT_LE(next.head<model::kStates>().norm(), 1e-15);
    EXPECT_LE(r.norm(), 1e-12);
  }
}

TEST(NonlinearPrediction, TheDamperOnlyDissipates) {
  SedanFixture f;
  const model::DampingBounds bounds = model::DampingBounds::of(f.car.parameters());
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> command(bounds.c_min, bounds.c_max), scale(0.2, 2.0);
  // k0 = 0: the ER law's stiffness part is a spring, not a damper.
  for (const DamperPrediction& d : {linear_valve(0.01), linear_valve(0.0), er_valve(0.01, 0.0)}) {
    NonlinearPrediction p(f.car, bounds, d, f.discrete.ts, 5);
    for (int trial = 0; trial < 50; ++trial) {
      PredictionState X = moving_state(f, d), next;
      X.head<model::kStates>() *= scale(rng);
      const model::CornerVector u(command(rng), command(rng), command(rng), command(rng));
      PeriodResiduals r;
      p.period(X, u, model::CornerVector::Zero(), model::CornerVector::Zero(), next, r);
      EXPECT_LE(energy(f, next), energy(f, X) * (1.0 + 1e-9)) << "trial " << trial;
      EXPECT_LT(energy(f, next), energy(f, X));
    }
  }
}

TEST(NonlinearPrediction, TheValveFollowsItsFirstOrderLag) {
  SedanFixture f;
  const model::DampingBounds bounds = model::DampingBounds::of(f.car.parameters());
  for (const DamperPrediction& d : {linear_valve(0.01), er_valve(0.015)}) {
    for (int substeps : {1, 4}) {
      NonlinearPrediction p(f.car, bounds, d, f.discrete.ts, substeps);
      const PredictionState X = moving_state(f, d);
      const model::CornerVector u(bounds.c_max, bounds.c_min, 2000.0, 1000.0);
      PredictionState next;
      PeriodResiduals r;
      p.period(X, u, model::CornerVector::Zero(), model::CornerVector::Zero(), next, r);
      const model::CornerVector sigma = p.valve_target(u);
      const double a = std::exp(-f.discrete.ts / d.time_constant);
      const model::CornerVector s0 = X.tail<4>();
      EXPECT_TRUE(next.tail<4>().isApprox(sigma + a * (s0 - sigma), 1e-12));
      EXPECT_TRUE(p.advance_valve(s0, u).isApprox(next.tail<4>(), 1e-12));
    }
  }
}

TEST(NonlinearPrediction, OnePeriodConvergesAsTheSubstepsShrink) {
  SedanFixture f;
  const model::DampingBounds bounds = model::DampingBounds::of(f.car.parameters());
  const DamperPrediction d = er_valve(0.01);
  const PredictionState X = moving_state(f, d);
  const model::CornerVector u(3000.0, 600.0, 2000.0, 1000.0), w0(0.01, 0, 0, 0), w1(0.02, 0.0, 0.0, 0.0);
  PeriodResiduals r;
  PredictionState reference;
  NonlinearPrediction(f.car, bounds, d, f.discrete.ts, 20).period(X, u, w0, w1, reference, r);
  double previous = 1e300;
  for (int substeps : {1, 2, 5}) {
    PredictionState next;
    NonlinearPrediction(f.car, bounds, d, f.discrete.ts, substeps).period(X, u, w0, w1, next, r);
    const double error = (next - reference).head<model::kStates>().norm();
    EXPECT_LT(error, previous) << substeps;
    previous = error;
  }
  EXPECT_LE(previous, 1e-3 * reference.head<model::kStates>().norm());
}

TEST(NonlinearMpc, CommandsAreAdmissibleFiniteAndAllocationFree) {
  SedanFixture f;
  const model::DampingBounds bounds = model::DampingBounds::of(f.car.parameters());
  for (const DamperPrediction& d : {linear_valve(0.01), er_valve(0.01)}) {
    NonlinearMpcSettings s(d);
    s.horizon = 20;
    NonlinearMpc mpc(f.car, f.discrete.ts, s);
    const model::CornerVector w = f.step_road(0.03);
    std::vector<model::StateVector> xs;
    for (int k = 1; k < 30; ++k) xs.push_back(f.passive_state_after_step(k, 0.03));
    testing::AllocationCounter counter;
    bool moved = false;
    for (const model::StateVector& x : xs) {
      const DampingCommand c = mpc.compute({0.0, nullptr, &x, &w});
      EXPECT_FALSE(c.fallback);
      EXPECT_TRUE(c.damping.allFinite());
      EXPECT_TRUE((c.damping.array() >= bounds.c_min).all() && (c.damping.array() <= bounds.c_max).all());
      moved = moved || !c.damping.isApprox(bounds.nominal);
    }
    EXPECT_EQ(counter.allocations(), 0u);
    EXPECT_TRUE(moved) << "the law never left the nominal damping on a 3 cm step";
  }
}

TEST(NonlinearMpc, FallsBackToAnAdmissibleCommandOnANonFiniteState) {
  SedanFixture f;
  const model::DampingBounds bounds = model::DampingBounds::of(f.car.parameters());
  NonlinearMpcSettings s(linear_valve(0.01));
  s.horizon = 10;
  NonlinearMpc mpc(f.car, f.discrete.ts, s);
  const model::CornerVector w = f.step_road(0.03);
  model::StateVector x = f.passive_state_after_step(5, 0.03);
  ASSERT_FALSE(mpc.compute({0.0, nullptr, &x, &w}).fallback);
  x(3) = std::nan("");
  const DampingCommand c = mpc.compute({0.0, nullptr, &x, &w});
  EXPECT_TRUE(c.fallback);
  EXPECT_TRUE(c.damping.allFinite());
  EXPECT_TRUE((c.damping.array() >= bounds.c_min).all() && (c.damping.array() <= bounds.c_max).all());
  // And it recovers with the next finite state.
  x = f.passive_state_after_step(6, 0.03);
  EXPECT_FALSE(mpc.compute({0.0, nullptr, &x, &w}).fallback);
}

std::string factory_error(const std::string& text, const realtime_catalogue::ControllerContext& context) {
  testing::ParsedSettings p(text);
  try {
    catalogue::make_controller("nmpc", context, &p.table);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(NonlinearMpc, SettingsAreCheckedAndNamed) {
  SedanFixture f;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"horizon = 1", "horizon"},
      {"substeps = 0", "substeps"},
      {"tyre_load_weight = -1.0", "tyre_load_weight"},
      {"step_limit = 1.5", "step_limit"},
      {"newton_steps = 0", "newton_steps"},
      {"kappa = 0.0", "kappa"},
      {"preview_noise = -0.001", "preview_noise"},
      {"preview = \"ahead\"", "preview"},
      {"damper_model = \"er\"", "damper_model"},
      {"horizons = 10", "horizons"}};
  for (const auto& [text, key] : cases) {
    const std::string error = factory_error(text, f.context);
    EXPECT_NE(error.find("settings.toml"), std::string::npos) << text << ": " << error;
    EXPECT_NE(error.find(key), std::string::npos) << text << ": " << error;
  }
  EXPECT_EQ(factory_error("horizon = 20\ntyre_load_weight = 0.5", f.context), "");
}

}  // namespace
}  // namespace semiactive::control
