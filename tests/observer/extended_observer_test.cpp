#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "../support/allocation_counter.hpp"
#include "observer_fixtures.hpp"
#include "semiactive/observer/extended_observer.hpp"

namespace semiactive {
namespace {

using model::MeasurementSet;
using observer::DesignMethod;

struct Truth {
  observer::AugmentedVector xa;
};

observer::AugmentedVector initial_truth() {
  observer::AugmentedVector xa = observer::AugmentedVector::Zero();
  xa(0) = 0.01;    // heave [m]
  xa(1) = -0.004;  // roll [rad]
  xa(2) = 0.003;   // pitch [rad]
  xa(3) = 0.004;
  xa(8) = 0.05;                              // roll rate
  xa.tail<4>() << 0.02, 0.01, -0.01, 0.015;  // road [m]
  return xa;
}

/// A bounded, varying damper force beyond nominal [N].
model::CornerVector input_at(int k) {
  model::CornerVector u;
  for (int c = 0; c < 4; ++c) u(c) = 300.0 * std::sin(0.07 * k + c) + 100.0 * std::cos(0.31 * k * (c + 1));
  return u;
}

/// Simulates the augmented linear model with the observer fed the same u; returns the scaled error
/// norm at the end divided by the one at the start.
double error_ratio(const observer::ObserverGain& gain, int steps) {
  const observer::ExtendedObserver obs_template(testing::sedan(), gain);
  observer::ExtendedObserver obs = obs_template;
  const observer::AugmentedModel& m = obs.model();
  const observer::AugmentedVector T = gain.state_scale;
  observer::AugmentedVector xa = initial_truth();
  obs.reset(model::StateVector::Zero(), model::CornerVector::Zero());  // wrong: all zero
  const double e0 = (obs.augmented_state() - xa).cwiseQuotient(T).norm();
  model::CornerVector u_prev = model::CornerVector::Zero();
  for (int k = 0; k < steps; ++k) {
    const model::MeasurementVector y = m.C * xa + m.D * u_prev;
    obs.update_with_input(y, u_prev);
    EXPECT_TRUE(obs.last_update_ok());
    const model::CornerVector u = input_at(k);
    xa = m.A * xa + m.B * u;
    u_prev = u;
  }
  // The last update estimated the state before the final propagation.
  const observer::AugmentedVector x_k = m.A.partialPivLu().solve(xa - m.B * u_prev);
  return (obs.augmented_state() - x_k).cwiseQuotient(T).norm() / e0;
}

TEST(ExtendedObserver, ErrorConvergesFromAWrongInitialStateSlidesConstantRoad) {
  if (!observer_design::lmi_design_available()) GTEST_SKIP() << testing::kWithoutCsdp;
  for (DesignMethod method : {DesignMethod::lmi, DesignMethod::riccati}) {
    EXPECT_LT(error_ratio(testing::sedan_gain(MeasurementSet::slides, method), 600), 1e-8)
        << to_string(method);
  }
}

TEST(ExtendedObserver, ErrorConvergesFromAWrongInitialStateProductionLeakyRoad) {
  if (!observer_design::lmi_design_available()) GTEST_SKIP() << testing::kWithoutCsdp;
  for (DesignMethod method : {DesignMethod::lmi, DesignMethod::riccati}) {
    EXPECT_LT(error_ratio(testing::sedan_gain(MeasurementSet::production, method), 600), 1e-8)
        << to_string(method);
  }
}

TEST(ExtendedObserver, FilteredFormGivesTheSlidesPredictions) {
  const observer::ObserverGain& gain = testing::sedan_gain(MeasurementSet::slides, DesignMethod::riccati);
  observer::ExtendedObserver obs(testing::sedan(), gain);
  const observer::AugmentedModel& m = obs.model();
  observer::AugmentedVector xa = initial_truth();
  observer::AugmentedVector predictor = observer::AugmentedVector::Zero();  // x_hat[k|k-1], slides' form
  obs.reset(model::StateVector::Zero(), model::CornerVector::Zero());
  model::CornerVector u_prev = model::CornerVector::Zero();
  for (int k = 0; k < 50; ++k) {
    const model::MeasurementVector y = m.C * xa + m.D * u_prev;
    obs.update_with_input(y, u_prev);
    const model::CornerVector u = input_at(k);
    // Slides: x_hat[k+1] = A x_hat[k] + B u + L (y[k] - C x_hat[k] - D u_prev).
    predictor = m.A * predictor + m.B * u + gain.L * (y - m.C * predictor - m.D * u_prev);
    const observer::AugmentedVector from_filter = m.A * obs.augmented_state() + m.B * u;
    EXPECT_LT((from_filter - predictor).cwiseQuotient(gain.state_scale).norm(), 1e-8) << k;
    xa = m.A * xa + m.B * u;
    u_prev = u;
  }
}

TEST(ExtendedObserver, FormsTheLpvInputFromItsDeflectionRateEstimate) {
  const model::FullCarModel& car = testing::sedan();
  observer::ExtendedObserver obs(car, testing::sedan_gain(MeasurementSet::slides, DesignMethod::riccati));
  model::StateVector x0 = model::StateVector::Zero();
  x0(model::state::velocity) = 0.2;      // heave rate
  x0(model::state::velocity + 1) = 0.1;  // roll rate
  obs.reset(x0, model::CornerVector::Zero());
  const model::MeasurementVector y = obs.model().C.leftCols<model::kStates>() * x0;
  const model::CornerValues nominal = car.parameters().nominal_damping();
  model::CornerVector c_nom;
  c_nom << nominal[0], nominal[1], nominal[2], nominal[3];
  obs.update(y, c_nom);
  EXPECT_LT(obs.last_input().norm(), 1e-12);  // nominal damping: no input beyond the nominal
  obs.reset(x0, model::CornerVector::Zero());
  const model::CornerVector c = model::CornerVector::Constant(3000.0);
  const model::CornerVector rho = car.deflection_rate(x0);
  obs.update(y, c);
  EXPECT_LT((obs.last_input() - (c - c_nom).cwiseProduct(rho)).norm(), 1e-9);
}

TEST(ExtendedObserver, DampingInterfaceConvergesOnTheLpvPlant) {
  // The plant applies the true force (c - c_nom) rho_true; the observer its own (c - c_nom) rho_hat.
  const model::FullCarModel& car = testing::sedan();
  observer::ExtendedObserver obs(car, testing::sedan_gain(MeasurementSet::slides, DesignMethod::riccati));
  const observer::AugmentedModel& m = obs.model();
  const model::CornerValues nominal = car.parameters().nominal_damping();
  model::CornerVector c_nom;
  c_nom << nominal[0], nominal[1], nominal[2], nominal[3];
  observer::AugmentedVector xa = initial_truth();
  obs.reset(model::StateVector::Zero(), model::CornerVector::Zero());
  const double e0 = (obs.augmented_state() - xa).cwiseQuotient(obs.gain().state_scale).norm();
  model::CornerVector c_prev = c_nom;
  double e = 0.0;
  for (int k = 0; k < 600; ++k) {
    // The accelerometers see the force at the sample instant: damping in force, current rate.
    const model::CornerVector rho_now =
        car.deflection_map() * xa.segment<model::kPositions>(model::state::velocity);
    const model::MeasurementVector y = m.C * xa + m.D * (c_prev - c_nom).cwiseProduct(rho_now);
    obs.update(y, c_prev);
    e = (obs.augmented_state() - xa).cwiseQuotient(obs.gain().state_scale).norm();
    model::CornerVector c;
    for (int i = 0; i < 4; ++i) c(i) = 1500.0 + 1200.0 * std::sin(0.05 * k + i);  // within [300, 4000]
    const model::CornerVector rho =
        car.deflection_map() * xa.segment<model::kPositions>(model::state::velocity);
    const model::CornerVector u = (c - c_nom).cwiseProduct(rho);
    xa = m.A * xa + m.B * u;
    c_prev = c;
  }
  EXPECT_LT(e / e0, 1e-6);
}

TEST(ExtendedObserver, NonFiniteMeasurementSkipsTheCorrectionWithoutNan) {
  observer::ExtendedObserver obs(testing::sedan(),
                                 testing::sedan_gain(MeasurementSet::slides, DesignMethod::riccati));
  obs.reset(model::StateVector::Zero(), model::CornerVector::Constant(0.01));
  obs.update(model::MeasurementVector::Zero(), model::CornerVector::Constant(1500.0));
  ASSERT_TRUE(obs.last_update_ok());
  const observer::AugmentedVector before = obs.augmented_state();
  model::MeasurementVector y = model::MeasurementVector::Zero();
  y(3) = std::numeric_limits<double>::quiet_NaN();
  obs.update(y, model::CornerVector::Constant(1500.0));
  EXPECT_FALSE(obs.last_update_ok());
  EXPECT_EQ(obs.skipped_corrections(), 1);
  EXPECT_TRUE(obs.state().allFinite());
  EXPECT_TRUE(obs.road().allFinite());
  // The estimate is the prediction alone.
  const observer::AugmentedModel& m = obs.model();
  EXPECT_LT((obs.augmented_state() - (m.A * before + m.B * obs.last_input())).norm(), 1e-12);
  y(3) = std::numeric_limits<double>::infinity();
  obs.update(y, model::CornerVector::Constant(std::numeric_limits<double>::quiet_NaN()));
  EXPECT_FALSE(obs.last_update_ok());
  EXPECT_TRUE(obs.augmented_state().allFinite());
  obs.update(model::MeasurementVector::Zero(), model::CornerVector::Constant(1500.0));
  EXPECT_TRUE(obs.last_update_ok());
}

TEST(ExtendedObserver, UpdateDoesNotAllocate) {
  // A nominal gain (one filter gain, as the default) and the shipped scheduled gain of the option (5 gains
  // interpolated in the damping command, which changes at every step here).
  for (const observer::ObserverGain* gain :
       {&testing::sedan_gain(MeasurementSet::production, DesignMethod::riccati),
        &testing::scheduled_gain(MeasurementSet::slides)}) {
    observer::ExtendedObserver obs(testing::sedan(), *gain);
    obs.reset(model::StateVector::Zero(), model::CornerVector::Zero());
    model::MeasurementVector y = model::MeasurementVector::Constant(0.001);
    model::CornerVector c = model::CornerVector::Constant(2000.0);
    double sink = 0.0;
    testing::AllocationCounter counter;
    for (int k = 0; k < 1000; ++k) {
      y(k % 8) += 1e-4;
      c(k % 4) = k % 3 == 0 ? 300.0 : 4000.0;
      obs.update(y, c);
      sink += obs.state()(0) + obs.road()(1);
    }
    obs.reset(model::StateVector::Zero(), model::CornerVector::Zero());
    EXPECT_EQ(counter.allocations(), 0u) << observer::to_string(gain->damping);
    EXPECT_TRUE(std::isfinite(sink));
    EXPECT_EQ(obs.gain_count(), gain->filter_gains.empty() ? 1 : static_cast<int>(gain->filter_gains.size()));
  }
}

TEST(ExtendedObserver, RejectsAGainOfAnotherMeasurementSetOrSamplingPeriod) {
  const observer::ObserverGain& gain = testing::sedan_gain(MeasurementSet::slides, DesignMethod::riccati);
  const model::DiscreteModel production =
      model::discretise(testing::sedan(), gain.ts, MeasurementSet::production);
  try {
    observer::ExtendedObserver obs(testing::sedan(), production, gain);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("measurements 'slides'"), std::string::npos) << e.what();
  }
  const model::DiscreteModel slow = model::discretise(testing::sedan(), 0.01, MeasurementSet::slides);
  EXPECT_THROW(observer::ExtendedObserver(testing::sedan(), slow, gain), std::invalid_argument);
  observer::ObserverGain zero = gain;
  zero.L.setZero();  // lambda = 1: the road modes stay at z = 1, not stable
  EXPECT_THROW(observer::ExtendedObserver(testing::sedan(), zero), std::invalid_argument);
}

}  // namespace
}  // namespace semiactive
