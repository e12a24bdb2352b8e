#include "semiactive/ecu/control_unit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "../support/allocation_counter.hpp"
#include "semiactive/control/classic_laws.hpp"
#include "semiactive/hil/scenario_control_unit.hpp"
#include "semiactive/io/vehicle_file.hpp"
#include "semiactive/sim/observer_estimator.hpp"

namespace semiactive::ecu {
namespace {

using hil::make_scenario_control_unit;

sim::Scenario observer_scenario() {
  sim::Scenario s = sim::load_scenario(io::data_directory() / "scenarios" / "slides-bumps.toml");
  s.estimation = sim::Estimation::observer;
  s.observer = sim::ObserverKind::kalman;
  return s;
}

/// Measurements of a car standing on a road raised by `height` at every wheel (slides set: 4 body
/// accelerations, 4 unsprung displacements).
model::MeasurementVector raised(double height) {
  model::MeasurementVector y = model::MeasurementVector::Zero();
  y.tail<4>().setConstant(height);
  return y;
}

TEST(ControlUnit, RefusesAScenarioWithTheTrueState) {
  sim::Scenario s = observer_scenario();
  s.estimation = sim::Estimation::true_state;
  try {
    const std::unique_ptr<ControlUnit> unit = make_scenario_control_unit(s, "skyhook");
    FAIL() << "accepted the true state";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("control.estimation"), std::string::npos) << e.what();
  }
}

TEST(ControlUnit, StepAllocatesNothingAndCommandsStayAdmissible) {
  const std::unique_ptr<ControlUnit> owner = make_scenario_control_unit(observer_scenario(), "lpv-mpc");
  ControlUnit& unit = *owner;
  unit.step(raised(0.0), 0.0);  // first call: whatever a lazy first use may do
  testing::AllocationCounter counter;
  for (int k = 1; k < 200; ++k) {
    const control::DampingCommand& c = unit.step(raised(k > 50 ? 0.03 : 0.0), k * unit.ts());
    for (int i = 0; i < 4; ++i) {
      ASSERT_TRUE(std::isfinite(c.damping(i)));
      ASSERT_GE(c.damping(i), unit.bounds().c_min);
      ASSERT_LE(c.damping(i), unit.bounds().c_max);
    }
  }
  model::MeasurementVector broken = raised(0.03);
  broken(2) = std::nan("");
  unit.step(broken, 1.0);
  EXPECT_EQ(counter.allocations(), 0u);
  EXPECT_FALSE(unit.estimate_ok());  // the NaN was seen and not used
}

TEST(ControlUnit, EstimateFindsARaisedRoadAtRest) {
  // A car at rest on a road 3 cm higher: once the transient is over, every measurement agrees with the
  // road at 3 cm (body and wheels up by as much, no acceleration), and the estimate must get there.
  const std::unique_ptr<ControlUnit> owner = make_scenario_control_unit(observer_scenario(), "passive");
  ControlUnit& unit = *owner;
  for (int k = 0; k < 1000; ++k) unit.step(raised(0.03), k * unit.ts());
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(unit.road()(i), 0.03, 1e-3) << "corner " << i;
  EXPECT_NEAR(unit.state()(model::state::heave), 0.03, 1e-3);
}

TEST(ControlUnit, ResetRepeatsTheSameCommands) {
  const std::unique_ptr<ControlUnit> owner = make_scenario_control_unit(observer_scenario(), "lpv-mpc");
  ControlUnit& unit = *owner;
  std::vector<model::CornerVector> first, second;
  for (int pass = 0; pass < 2; ++pass) {
    ASSERT_TRUE(unit.reset());
    for (int k = 0; k < 100; ++k)
      (pass == 0 ? first : second).push_back(unit.step(raised(k > 20 ? 0.02 : 0.0), k * unit.ts()).damping);
  }
  EXPECT_EQ(first, second);
  EXPECT_EQ(unit.steps(), 100);
}

TEST(ControlUnit, MeasuredDampingEntersTheEstimate) {
  // The damping in force enters the observer's model: a different (measured) damping gives a different
  // estimate for the same measurements, and a NaN entry means "the last command".
  const std::unique_ptr<ControlUnit> unit_a = make_scenario_control_unit(observer_scenario(), "skyhook");
  const std::unique_ptr<ControlUnit> unit_b = make_scenario_control_unit(observer_scenario(), "skyhook");
  ControlUnit &a = *unit_a, &b = *unit_b;
  const model::CornerVector unknown = model::CornerVector::Constant(std::nan(""));
  const model::CornerVector stiff = model::CornerVector::Constant(a.bounds().c_max);
  for (int k = 0; k < 60; ++k) {
    const model::MeasurementVector y = raised(k > 10 ? 0.02 : 0.0);
    a.step(y, unknown, k * a.ts());
    b.step(y, stiff, k * b.ts());
  }
  EXPECT_GT((a.state() - b.state()).norm(), 1e-6);
}

TEST(ControlUnit, BuiltFromTheCoreAloneCommandsAsTheScenariosUnit) {
  // The unit needs no configuration: the car, the period, the sensors, a Kalman filter and Skyhook given in
  // code command what the unit a scenario describes commands, step for step.
  const sim::Scenario scenario = observer_scenario();
  const observer::KalmanSettings kalman = sim::scenario_kalman_settings(scenario);
  ControlUnit core(
      scenario.vehicle, scenario.ts, scenario.sensors.set,
      [&kalman](const model::FullCarModel& car, const model::DiscreteModel& discrete) {
        return std::make_unique<observer::KalmanEstimator>(car, discrete, kalman);
      },
      [](const model::FullCarModel& car, const model::DiscreteModel&) {
        return control::make_skyhook(car, control::SkyhookSettings{});
      },
      scenario.speed_mps);
  const std::unique_ptr<ControlUnit> configured = make_scenario_control_unit(scenario, "skyhook");
  for (int k = 0; k < 200; ++k) {
    const model::MeasurementVector y = raised(k > 30 ? 0.02 * std::sin(0.1 * k) : 0.0);
    ASSERT_EQ(core.step(y, k * core.ts()).damping, configured->step(y, k * configured->ts()).damping)
        << "step " << k;
  }
  EXPECT_EQ(core.state(), configured->state());
  EXPECT_EQ(core.measurements(), model::MeasurementSet::slides);
  EXPECT_THROW(ControlUnit(scenario.vehicle, 0.0, scenario.sensors.set, nullptr, nullptr),
               std::invalid_argument);
}

}  // namespace
}  // namespace semiactive::ecu
