#include "semiactive/control/classic_laws.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "mpc_test_support.hpp"
#include "semiactive/control/corner_signals.hpp"

namespace semiactive::control {
namespace {

using catalogue::controller_catalogue;
using catalogue::make_controller;
using realtime_catalogue::ControllerInfo;
using testing::SedanFixture;

/// A state where every corner of the body moves at `body` [m/s] (pure heave) and every wheel at `wheel`.
model::StateVector moving(double body, double wheel) {
  model::StateVector x = model::StateVector::Zero();
  x(model::state::velocity + model::state::heave) = body;
  for (int c = 0; c < 4; ++c) x(model::state::velocity + model::state::wheel_fl + c) = wheel;
  return x;
}

DampingCommand run(Controller& law, const model::StateVector& x, double body_acceleration = 0.0) {
  model::MeasurementVector y = model::MeasurementVector::Zero();
  y.head<4>().setConstant(body_acceleration);
  const model::CornerVector w = model::CornerVector::Zero();
  return law.compute({0.0, &y, &x, &w});
}

struct Laws : ::testing::Test {
  SedanFixture f;
  model::DampingBounds b = model::DampingBounds::of(f.car.parameters());
  std::unique_ptr<Controller> make(const char* name) { return make_controller(name, f.context); }
};

TEST_F(Laws, PassiveSoftHardAreConstant) {
  auto passive = make("passive"), soft = make("soft"), hard = make("hard");
  for (const model::StateVector& x :
       {moving(0.3, -0.2), moving(-0.1, 0.4), model::StateVector::Zero().eval()}) {
    EXPECT_EQ(run(*passive, x).damping, b.nominal);
    EXPECT_EQ(run(*soft, x).damping, model::CornerVector::Constant(b.c_min));
    EXPECT_EQ(run(*hard, x).damping, model::CornerVector::Constant(b.c_max));
  }
}

TEST_F(Laws, SkyhookIsHardWhenBodyVelocityAndDeflectionRateHaveTheSameSign) {
  auto sky = make("skyhook");
  // body up 0.3, wheel up 0.1: deflection rate +0.2, same sign as the body velocity
  EXPECT_EQ(run(*sky, moving(0.3, 0.1)).damping, model::CornerVector::Constant(b.c_max));
  EXPECT_EQ(run(*sky, moving(-0.3, -0.1)).damping, model::CornerVector::Constant(b.c_max));
  // body up 0.1, wheel up 0.3: deflection rate -0.2, opposite
  EXPECT_EQ(run(*sky, moving(0.1, 0.3)).damping, model::CornerVector::Constant(b.c_min));
  EXPECT_EQ(run(*sky, moving(-0.1, -0.3)).damping, model::CornerVector::Constant(b.c_min));
}

TEST_F(Laws, ContinuousSkyhookTracksTheSkyForceInsideTheBounds) {
  auto sky = make("skyhook-continuous");
  SkyhookSettings s;
  const DampingCommand c = run(*sky, moving(0.1, -0.9));  // rate 1.0, c = c_sky * 0.1 / 1.0 = 250 -> c_min
  EXPECT_EQ(c.damping, model::CornerVector::Constant(std::fmax(b.c_min, s.sky_damping * 0.1)));
  const DampingCommand d = run(*sky, moving(0.2, 0.0));  // rate 0.2, c = 2500 inside the range
  EXPECT_NEAR(d.damping(0), s.sky_damping, 1e-9);
}

TEST_F(Laws, GroundhookIsHardWhenWheelVelocityAndDeflectionRateHaveOppositeSigns) {
  auto ground = make("groundhook");
  // wheel up 0.3, body up 0.1: rate -0.2, wheel velocity +0.3: opposite
  EXPECT_EQ(run(*ground, moving(0.1, 0.3)).damping, model::CornerVector::Constant(b.c_max));
  // wheel down 0.3, body 0: rate +0.3, opposite
  EXPECT_EQ(run(*ground, moving(0.0, -0.3)).damping, model::CornerVector::Constant(b.c_max));
  // wheel up 0.1, body up 0.3: rate +0.2, same sign
  EXPECT_EQ(run(*ground, moving(0.3, 0.1)).damping, model::CornerVector::Constant(b.c_min));
}

TEST_F(Laws, AddIsHardWhenAccelerationAndDeflectionRateHaveTheSameSign) {
  auto add = make("add");
  EXPECT_EQ(run(*add, moving(0.3, 0.1), 2.0).damping, model::CornerVector::Constant(b.c_max));
  EXPECT_EQ(run(*add, moving(0.3, 0.1), -2.0).damping, model::CornerVector::Constant(b.c_min));
  EXPECT_EQ(run(*add, moving(0.1, 0.3), -2.0).damping, model::CornerVector::Constant(b.c_max));
  EXPECT_EQ(run(*add, moving(0.1, 0.3), 2.0).damping, model::CornerVector::Constant(b.c_min));
}

TEST_F(Laws, ShAddSwitchesBetweenSkyhookAndAddAtTheCrossover) {
  auto mixed = make("sh-add");
  ShAddSettings s;
  // body velocity 0.3, rate +0.2 (Skyhook: hard); acceleration negative (ADD: soft)
  const double small = -0.5 * s.alpha * 0.3, large = -2.0 * s.alpha * 0.3;
  EXPECT_EQ(run(*mixed, moving(0.3, 0.1), small).damping, model::CornerVector::Constant(b.c_max));
  EXPECT_EQ(run(*mixed, moving(0.3, 0.1), large).damping, model::CornerVector::Constant(b.c_min));
}

TEST_F(Laws, NonFiniteEstimateGivesNominalAndFallback) {
  for (const ControllerInfo& info : controller_catalogue()) {
    if (info.name == "soft" || info.name == "hard" || info.name == "passive") continue;
    if (info.name.find("mpc") != std::string::npos) continue;  // tested in lpv_mpc_test / optimal_mpc_test
    if (info.name == "replay") continue;  // plays a file whatever the state: tests/catalogue/replay_law_test
    auto law = make_controller(info.name, f.context);
    model::StateVector x = moving(0.3, 0.1);
    x(model::state::velocity + model::state::heave) = std::nan("");
    const DampingCommand c = run(*law, x, 1.0);
    EXPECT_TRUE(c.fallback) << info.name;
    for (int i = 0; i < 4; ++i) {
      EXPECT_TRUE(std::isfinite(c.damping(i))) << info.name;
      EXPECT_GE(c.damping(i), b.c_min) << info.name;
      EXPECT_LE(c.damping(i), b.c_max) << info.name;
    }
  }
}

TEST_F(Laws, FactoryRejectsBadSettingsWithFileAndKey) {
  auto expect_message = [&](const char* name, const std::string& text, const std::string& key) {
    testing::ParsedSettings t(text);
    try {
      make_controller(name, f.context, &t.table);
      ADD_FAILURE() << name << " accepted " << text;
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("settings.toml"), std::string::npos) << what;
      EXPECT_NE(what.find(key), std::string::npos) << what;
    }
  };
  expect_message("skyhook", "sky_damping = -5\n", "sky_damping");
  expect_message("groundhook", "ground_damping = 2e7\n", "ground_damping");
  expect_message("hybrid", "alpha = 1.5\n", "alpha");
  expect_message("sh-add", "alpha = -1\n", "alpha");
  expect_message("passive", "unknown = 1\n", "unknown");
  expect_message("skyhook", "sky_damping = \"soft\"\n", "sky_damping");
  EXPECT_THROW(make_controller("no-such-law", f.context), std::invalid_argument);
}

}  // namespace
}  // namespace semiactive::control
