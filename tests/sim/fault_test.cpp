#include "semiactive/sim/fault.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "semiactive/damper/ideal_damper.hpp"
#include "semiactive/io/vehicle_file.hpp"
#include "semiactive/plant/sensors.hpp"
#include "semiactive/road/road_segment.hpp"
#include "semiactive/sim/divergence_guard.hpp"

namespace semiactive::sim {
namespace {

constexpr double kTs = 0.005;

Fault fault(FaultKind kind, double start, double end) {
  Fault f;
  f.kind = kind;
  f.start_s = start;
  f.end_s = end;
  return f;
}

model::MeasurementVector ramp(double t) {
  model::MeasurementVector y;
  for (int i = 0; i < model::kMeasurements; ++i) y(i) = (i + 1) * t;
  return y;
}

TEST(FaultInjector, SensorFaultsActOnTheirChannelInsideTheirWindowOnly) {
  Fault dropout = fault(FaultKind::sensor_dropout, 1.0, 2.0);
  dropout.sensor = 2;
  Fault held = fault(FaultKind::sensor_dropout, 1.0, 2.0);
  held.sensor = 3;
  held.hold = true;
  Fault stuck = fault(FaultKind::sensor_stuck, 1.0, 2.0);
  stuck.sensor = 4;
  Fault drift = fault(FaultKind::sensor_drift, 1.0, 2.0);
  drift.sensor = 5;
  drift.drift = 0.5;
  FaultInjector faults({dropout, held, stuck, drift}, kTs, 300.0, 4000.0, 0.01);
  for (int k = 0; k < 600; ++k) {
    const double t = k * kTs;
    model::MeasurementVector y = ramp(t);
    faults.measure(t, y);
    const bool on = t >= 1.0 && t < 2.0;
    for (int i : {0, 1, 6, 7}) EXPECT_EQ(y(i), ramp(t)(i));
    EXPECT_EQ(std::isnan(y(2)), on) << t;
    if (on) {
      EXPECT_NEAR(y(3), ramp(1.0 - kTs)(3), 1e-12);  // the last value before the dropout
      EXPECT_NEAR(y(4), ramp(1.0 - kTs)(4), 1e-12);
      EXPECT_NEAR(y(5), ramp(t)(5) + 0.5 * (t - 1.0), 1e-12);
    } else {
      EXPECT_EQ(y(3), ramp(t)(3));
      EXPECT_EQ(y(5), ramp(t)(5));
    }
  }
}

TEST(FaultInjector, SpikesComeAtTheirRate) {
  Fault spikes = fault(FaultKind::sensor_spikes, 0.0, 100.0);
  spikes.sensor = 0;
  spikes.amplitude = 50.0;
  spikes.rate = 4.0;
  FaultInjector faults({spikes}, kTs, 300.0, 4000.0, 0.01);
  int count = 0;
  for (int k = 0; k < 20000; ++k) {
    model::MeasurementVector y = model::MeasurementVector::Zero();
    faults.measure(k * kTs, y);
    if (y(0) != 0.0) {
      EXPECT_EQ(std::fabs(y(0)), 50.0);
      ++count;
    }
    EXPECT_EQ(y.tail<7>().cwiseAbs().sum(), 0.0);
  }
  EXPECT_NEAR(count, 400.0, 4.0 * std::sqrt(400.0));  // Poisson: 4 per second over 100 s
}

TEST(FaultInjector, ActuatorFaults) {
  Fault stuck = fault(FaultKind::damper_stuck, 0.0, 1.0);
  stuck.corner = 1;
  stuck.stuck_at_max = true;
  Fault slow = fault(FaultKind::damper_slow, 0.5, 10.0);
  slow.corner = 2;
  slow.slowdown = 10.0;
  FaultInjector faults({stuck, slow}, kTs, 300.0, 4000.0, 0.01);
  // The slow valve after a step from c_min to c_max at 0.5 s: 63 % after tau (10 - 1) x 10 ms = 90 ms.
  double at_tau = 0.0;
  for (int k = 0; k < 200; ++k) {
    const double t = k * kTs;
    model::CornerVector c = model::CornerVector::Constant(t < 0.5 ? 300.0 : 4000.0);
    faults.actuate(t, c);
    EXPECT_EQ(c(1), t < 1.0 ? 4000.0 : (t < 0.5 ? 300.0 : 4000.0));
    EXPECT_EQ(c(0), t < 0.5 ? 300.0 : 4000.0);
    EXPECT_GE(c(2), 300.0);
    EXPECT_LE(c(2), 4000.0);
    if (std::fabs(t - (0.5 + 0.09 - kTs)) < 1e-9) at_tau = c(2);
  }
  EXPECT_NEAR((at_tau - 300.0) / 3700.0, 1.0 - std::exp(-1.0), 0.01);

  FaultInjector delayed({fault(FaultKind::delay, 0.0, 1.0)}, kTs, 300.0, 4000.0, 0.01);
  model::CornerVector first = model::CornerVector::Constant(1000.0),
                      second = model::CornerVector::Constant(2000.0);
  delayed.actuate(0.0, first);
  delayed.actuate(kTs, second);
  EXPECT_EQ(second(0), 1000.0);  // the command of the period before
}

TEST(FaultInjector, PayloadChangesThePlantsCarOnly) {
  const model::VehicleParameters p = io::load_vehicle(io::data_directory() / "vehicles" / "sedan.toml");
  Fault payload = fault(FaultKind::payload, 0.0, 10.0);
  payload.mass_change = 0.3;
  payload.cog_shift_m = 0.1;
  const model::VehicleParameters heavy = faulty_vehicle(p, {payload});
  EXPECT_DOUBLE_EQ(heavy.sprung_mass, 1.3 * p.sprung_mass);
  EXPECT_DOUBLE_EQ(heavy.pitch_inertia, 1.3 * p.pitch_inertia);
  EXPECT_DOUBLE_EQ(heavy.lf, p.lf + 0.1);
  EXPECT_DOUBLE_EQ(heavy.wheelbase(), p.wheelbase());
  EXPECT_NO_THROW(model::validate(heavy));
}

TEST(DivergenceGuard, ResetsADivergedEstimateAndLeavesAGoodOneAlone) {
  const model::VehicleParameters p = io::load_vehicle(io::data_directory() / "vehicles" / "sedan.toml");
  const model::FullCarModel car(p);
  const road::WheelRoad road(road::make_road_profile({}), 20.0, p.wheelbase());
  const model::DampingBounds b = model::DampingBounds::of(p);
  plant::FullCarPlant plant(car, std::make_unique<damper::IdealDamper>(b, 0.0), road);
  model::StateVector x0 = model::StateVector::Zero();
  x0(model::state::heave) = 0.02;
  plant.reset(0.0, x0);
  const model::MeasurementVector noise = model::MeasurementVector::Constant(0.01);
  DivergenceGuard guard(std::make_unique<TrueStateEstimator>(), car, model::MeasurementSet::slides, noise);
  guard.reset(model::StateVector::Zero(), model::CornerVector::Zero());
  for (int k = 0; k < 200; ++k) {  // the truth explains the exact measurements
    guard.update(plant::Sensors::exact(plant, model::MeasurementSet::slides), b.nominal, plant);
    plant.advance(kTs, b.nominal);
  }
  EXPECT_EQ(guard.resets(), 0);
  EXPECT_LT(guard.statistic(), 1e-6);
  // A sensor drifting to a thousand sigmas: the estimate no longer explains the measurements.
  for (int k = 0; k < 200; ++k) {
    model::MeasurementVector y = plant::Sensors::exact(plant, model::MeasurementSet::slides);
    y(4) += 10.0;
    guard.update(y, b.nominal, plant);
    plant.advance(kTs, b.nominal);
  }
  EXPECT_GE(guard.resets(), 1);
  EXPECT_LE(guard.resets(), 200 / DivergenceSettings{}.window);  // not every step: a pause after each
}

}  // namespace
}  // namespace semiactive::sim
