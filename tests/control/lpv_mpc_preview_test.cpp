// The road over the horizon of lpv-mpc: the look-ahead sensor's (the wheelbase preview:
// wheelbase_preview_test.cpp), no allocation with either preview, and the set-up checks of the preview
// settings.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "../support/allocation_counter.hpp"
#include "mpc_test_support.hpp"
#include "semiactive/control/lpv_mpc.hpp"

namespace semiactive::control {
namespace {

using catalogue::make_controller;
using realtime_catalogue::ControllerContext;
using testing::SedanFixture;

constexpr double kSpeed = 20.0;  // m/s: the rear meets the front's road L / v = 27 periods later

model::CornerVector front_road(int k) {
  return testing::bump_front_road(k);
}

TEST(LpvMpcPreview, LookAheadPreviewAddsTheSensorsChangesToTheEstimate) {
  SedanFixture f;
  LpvMpcSettings s = testing::slides_lpv_mpc();
  s.cost.horizon = 20;
  s.preview = RoadPreviewKind::look_ahead;
  LpvMpc mpc(f.car, f.discrete, s);
  const model::StateVector x = f.passive_state_after_step(30);
  const model::CornerVector w = f.step_road();
  RoadPreview p;
  p.heights.setZero(4, 50);
  for (int j = 0; j < 50; ++j) p.heights.col(j).setConstant(0.5 + 0.001 * j);  // sensor with an offset
  p.periods = 30;
  ControllerInput in{0.0, nullptr, &x, &w, kSpeed, &p};
  EXPECT_FALSE(mpc.compute(in).fallback);
  for (int j = 0; j < s.cost.horizon; ++j)
    EXPECT_LT((mpc.road_sequence().col(j) - (w.array() + 0.001 * j).matrix()).cwiseAbs().maxCoeff(), 1e-12);
  // A reading that does not reach over the horizon is not used: the road is held.
  p.periods = 10;
  EXPECT_FALSE(mpc.compute(in).fallback);
  EXPECT_TRUE(mpc.road_sequence().isApprox(w.replicate(1, s.cost.horizon)));
}

TEST(LpvMpcPreview, ComputeDoesNotAllocateWithPreview) {
  SedanFixture f;
  for (RoadPreviewKind kind : {RoadPreviewKind::wheelbase, RoadPreviewKind::look_ahead}) {
    LpvMpcSettings s = testing::slides_lpv_mpc();
    s.cost.horizon = 100;
    s.cost.input_blocks = 10;
    s.preview = kind;
    LpvMpc mpc(f.car, f.discrete, s);
    const model::StateVector x = f.passive_state_after_step(30);
    RoadPreview p;
    p.heights.setConstant(4, 120, 0.01);
    p.periods = 120;
    for (int k = 0; k < 50; ++k) {
      const model::CornerVector w = front_road(k);
      ControllerInput in{k * f.discrete.ts, nullptr, &x, &w, kSpeed, &p};
      const testing::AllocationCounter counter;
      const DampingCommand c = mpc.compute(in);
      ASSERT_EQ(counter.allocations(), 0u) << k;
      ASSERT_FALSE(c.fallback);
    }
  }
}

TEST(LpvMpcPreview, FactoryChecksTheSensorReachesOverTheHorizon) {
  SedanFixture f;
  auto message = [&](const ControllerContext& context, const std::string& text) -> std::string {
    testing::ParsedSettings t(text);
    try {
      make_controller("lpv-mpc", context, &t.table);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  ControllerContext c = f.context;
  c.speed_mps = kSpeed;
  std::string what = message(c, "preview = \"look-ahead\"\nhorizon = 40\n");
  EXPECT_NE(what.find("preview"), std::string::npos) << what;
  EXPECT_NE(what.find("[preview]"), std::string::npos) << what;
  c.preview_distance_m = 2.0;  // 40 periods at 20 m/s need 3.9 m
  what = message(c, "preview = \"look-ahead\"\nhorizon = 40\n");
  EXPECT_NE(what.find("settings.toml"), std::string::npos) << what;
  EXPECT_NE(what.find("3.9 m"), std::string::npos) << what;
  c.preview_distance_m = 4.0;
  EXPECT_EQ(message(c, "preview = \"look-ahead\"\nhorizon = 40\n"), "");
  what = message(c, "preview = \"radar\"\n");
  EXPECT_NE(what.find("preview"), std::string::npos) << what;
  what = message(c, "horizon = 201\n");
  EXPECT_NE(what.find("horizon"), std::string::npos) << what;
  what = message(c, "horizon = 40\ninput_blocks = 8\nformulation = \"stagewise\"\n");
  EXPECT_NE(what.find("formulation"), std::string::npos) << what;
  what = message(c, "acceleration_cost = \"peak\"\n");
  EXPECT_NE(what.find("acceleration_cost"), std::string::npos) << what;
}

TEST(LpvMpcPreview, TheTrustRegionIsOnWithTheSensorAndItsKeyChecked) {
  SedanFixture f;
  ControllerContext c = f.context;
  c.speed_mps = kSpeed;
  c.preview_distance_m = 12.0;
  auto law = [&](const std::string& text) {
    testing::ParsedSettings t(text);
    return make_controller("lpv-mpc", c, &t.table);
  };
  auto step_limit = [&](const std::string& text) {
    const auto controller = law(text);
    return dynamic_cast<const LpvMpc&>(*controller).settings().solver.step_limit;
  };
  EXPECT_EQ(step_limit("preview = \"look-ahead\"\n"), kLookAheadStepLimit);
  EXPECT_EQ(step_limit("preview = \"wheelbase\"\n"), 1.0);
  EXPECT_EQ(step_limit(""), 1.0);
  EXPECT_EQ(step_limit("preview = \"look-ahead\"\nstep_limit = 1.0\n"), 1.0);
  EXPECT_EQ(step_limit("step_limit = 0.25\n"), 0.25);
  for (const char* bad : {"step_limit = 0.0\n", "step_limit = 1.5\n", "step_limit = nan\n"}) {
    try {
      law(bad);
      ADD_FAILURE() << bad;
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("settings.toml"), std::string::npos) << what;
      EXPECT_NE(what.find("step_limit"), std::string::npos) << what;
    }
  }
}

}  // namespace
}  // namespace semiactive::control
