#include "semiactive/limit/limit_plant.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "limit_fixture.hpp"
#include "semiactive/limit/limit_objective.hpp"
#include "semiactive/plant/full_car_plant.hpp"

namespace semiactive::limit {
namespace {

using testing::class_c;
using testing::PlantOf;
using testing::random_commands;

/// Runs the simulator's plant with the commands and checks the limit plant's period states and samples
/// against it, step by step.
void expect_same_as_simulator(const sim::Scenario& s, const std::vector<model::CornerVector>& u) {
  const PlantOf f(s);
  plant::FullCarPlant simulator(f.car, f.simulator_damper(), f.road, s.plant);
  simulator.reset(0.0);
  PeriodState X = f.plant.initial_state(), next;
  ASSERT_EQ((X.head<model::kStates>() - simulator.state()).cwiseAbs().maxCoeff(), 0.0);
  const model::CornerValues load = f.car.parameters().static_tyre_load();
  double t = 0.0, largest = 0.0;
  PeriodSamples samples;
  for (std::size_t k = 0; k < u.size(); ++k) {
    // The values the closed loop logs for each plant step (sim/closed_loop.cpp).
    std::vector<std::array<double, kSampleValues>> rows;
    simulator.advance(s.ts, u[k], [&](const plant::FullCarPlant& p) {
      const model::CornerVector tyre = p.tyre_force();
      rows.push_back({p.step_start_derivative()(model::state::velocity),
                      p.step_end_derivative()(model::state::velocity), tyre(0) - load[0], tyre(1) - load[1],
                      tyre(2) - load[2], tyre(3) - load[3]});
    });
    f.plant.period(t, X, u[k], next, samples);
    X = next;
    ASSERT_NEAR(t, simulator.time(), 1e-15);
    for (int i = 0; i < model::kStates; ++i)
      ASSERT_NEAR(X(i), simulator.state()(i), 1e-12 * (1.0 + std::fabs(X(i))))
          << "period " << k << " state " << i;
    for (int j = 0; j < samples.rows(); ++j) {
      ASSERT_NEAR(samples(j, 0), rows[static_cast<std::size_t>(j)][0], 1e-9) << "period " << k;
      ASSERT_NEAR(samples(j, 1), rows[static_cast<std::size_t>(j)][1], 1e-9) << "period " << k;
      for (int c = 0; c < 4; ++c)
        ASSERT_NEAR(samples(j, 2 + c), rows[static_cast<std::size_t>(j)][2 + c], 1e-7) << "period " << k;
    }
    largest = std::max(largest, std::fabs(samples(0, 0)));
  }
  EXPECT_GT(largest, 0.1);  // the road moved the car
}

TEST(LimitPlant, PeriodIsTheSimulatorsPlantForEachDamper) {
  for (const auto& [kind, tau] :
       {std::pair{sim::DamperKind::ideal, 0.01}, std::pair{sim::DamperKind::ideal, 0.0},
        std::pair{sim::DamperKind::er, 0.01}, std::pair{sim::DamperKind::er, 0.0}}) {
    const sim::Scenario s = class_c(1.0, kind, tau);
    SCOPED_TRACE(std::string(kind == sim::DamperKind::ideal ? "ideal" : "er") + " tau " +
                 std::to_string(tau));
    expect_same_as_simulator(s, random_commands(s.steps(), model::DampingBounds::of(s.vehicle), 3));
  }
}

/// The period's derivatives against central differences of the period itself, at a state the road has
/// excited, for each column of [X; u].
void expect_derivative_matches_differences(const sim::Scenario& s) {
  const PlantOf f(s);
  const model::DampingBounds b = model::DampingBounds::of(s.vehicle);
  const std::vector<model::CornerVector> u = random_commands(60, b, 11);
  const Trajectory run = simulate(f.plant, LimitObjective(f.plant, 60, ComfortWeighting::flat, 1.0), u);
  const std::size_t k = 57;
  const PeriodState X = run.states[k];
  const model::CornerVector uk = u[k];
  PeriodJacobian jac;
  PeriodSamples samples, plus, minus;
  PeriodState next, next_plus, next_minus;
  double t = run.times[k];
  f.plant.period(t, X, uk, next, samples, &jac);
  // A scale per variable: states by their size in the run, commands by the damping range.
  for (int v = 0; v < kPeriodVariables; ++v) {
    const double h = v < model::kStates  ? 1e-7 * std::max(1e-3, std::fabs(X(v)) + 1e-3)
                     : v < kPeriodStates ? (s.damper == sim::DamperKind::ideal ? 1e-3 : 1e-7)
                                         : 1e-3;
    PeriodState Xp = X, Xm = X;
    model::CornerVector up = uk, um = uk;
    if (v < kPeriodStates) {
      Xp(v) += h;
      Xm(v) -= h;
    } else {
      up(v - kPeriodStates) += h;
      um(v - kPeriodStates) -= h;
    }
    double tp = run.times[k], tm = run.times[k];
    f.plant.period(tp, Xp, up, next_plus, plus);
    f.plant.period(tm, Xm, um, next_minus, minus);
    const PeriodState dX = (next_plus - next_minus) / (2 * h);
    const PeriodState analytic =
        v < kPeriodStates ? PeriodState(jac.A.col(v)) : PeriodState(jac.B.col(v - kPeriodStates));
    for (int i = 0; i < kPeriodStates; ++i)
      EXPECT_NEAR(analytic(i), dX(i), 1e-5 * (1.0 + std::fabs(dX(i)))) << "d next(" << i << ") / d var " << v;
    for (int j = 0; j < samples.rows(); ++j) {
      for (int q = 0; q < kSampleValues; ++q) {
        const double fd = (plus(j, q) - minus(j, q)) / (2 * h);
        const double an = jac.samples(kSampleValues * j + q, v);
        const double scale = q < 2 ? 1.0 : 1e4;  // tyre loads are in N
        EXPECT_NEAR(an, fd, 1e-5 * (scale + std::fabs(fd)))
            << "sample " << j << " value " << q << " var " << v;
      }
    }
  }
  // Not a vacuous check: the command moves the next state and the acceleration.
  EXPECT_GT(jac.B.topRows<model::kStates>().cwiseAbs().maxCoeff(), 0.0);
  EXPECT_GT(jac.samples.rightCols<kCommands>().cwiseAbs().maxCoeff(), 0.0);
}

TEST(LimitPlant, DerivativeOfTheRk4StepMatchesFiniteDifferencesIdealDamperWithValveLag) {
  expect_derivative_matches_differences(class_c(0.5, sim::DamperKind::ideal, 0.01));
}

TEST(LimitPlant, DerivativeOfTheRk4StepMatchesFiniteDifferencesIdealDamperWithoutLag) {
  expect_derivative_matches_differences(class_c(0.5, sim::DamperKind::ideal, 0.0));
}

TEST(LimitPlant, DerivativeOfTheRk4StepMatchesFiniteDifferencesErDamper) {
  expect_derivative_matches_differences(class_c(0.5, sim::DamperKind::er, 0.01));
}

/// A command on a bound moves the damping when it moves inwards: its derivative is the one-sided one (the
/// SCP starts from bang-bang laws, every command on a bound).
TEST(LimitPlant, DerivativeInACommandOnABoundIsTheInwardOne) {
  for (const sim::DamperKind kind : {sim::DamperKind::ideal, sim::DamperKind::er}) {
    const sim::Scenario s = class_c(0.5, kind, 0.01);
    const PlantOf f(s);
    const model::DampingBounds b = model::DampingBounds::of(s.vehicle);
    const std::vector<model::CornerVector> u = random_commands(60, b, 13);
    const Trajectory run = simulate(f.plant, LimitObjective(f.plant, 60, ComfortWeighting::flat, 1.0), u);
    const std::size_t k = 50;
    const model::CornerVector on_bounds(b.c_min, b.c_max, b.c_min, b.c_max);
    PeriodJacobian jac;
    PeriodSamples samples, moved;
    PeriodState next, next_moved;
    double t = run.times[k];
    f.plant.period(t, run.states[k], on_bounds, next, samples, &jac);
    for (int c = 0; c < 4; ++c) {
      const double h = c % 2 == 0 ? 1e-3 : -1e-3;  // inwards
      model::CornerVector v = on_bounds;
      v(c) += h;
      double tm = run.times[k];
      f.plant.period(tm, run.states[k], v, next_moved, moved);
      const PeriodState fd = (next_moved - next) / h;
      ASSERT_GT(fd.cwiseAbs().maxCoeff(), 0.0);
      for (int i = 0; i < kPeriodStates; ++i)
        EXPECT_NEAR(jac.B(i, c), fd(i), 1e-4 * (1e-6 + std::fabs(fd(i)))) << "corner " << c << " state " << i;
    }
  }
}

TEST(LimitPlant, RejectsAControlPeriodThatIsNoWholeNumberOfPlantSteps) {
  const sim::Scenario s = class_c(0.5, sim::DamperKind::ideal, 0.01);
  const PlantOf f(s);
  try {
    const LimitPlant bad(f.car, f.road, s.plant, PlantOf::damper_settings(s), 0.0055);
    FAIL() << "took Ts = 5.5 ms with 1 ms plant steps";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("control.ts"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace semiactive::limit
