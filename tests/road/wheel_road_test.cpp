// Heights under the four wheels for a car at constant speed.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <stdexcept>

#include "semiactive/road/cosine_bump.hpp"
#include "semiactive/road/iso8608_road.hpp"
#include "semiactive/road/road_segment.hpp"
#include "semiactive/road/wheel_road.hpp"

using namespace semiactive::road;
using semiactive::model::Corner;

namespace {
constexpr auto fl = static_cast<int>(Corner::fl);
constexpr auto fr = static_cast<int>(Corner::fr);
constexpr auto rl = static_cast<int>(Corner::rl);
constexpr auto rr = static_cast<int>(Corner::rr);
}  // namespace

// Rear wheel heights at t equal the front ones at t - L/v, on a random road (independent tracks,
// so a left/right mix-up would show). Exact up to the rounding of x0 + v t (1e-12 m on heights).
TEST(WheelRoad, RearWheelsSeeFrontProfileDelayedByWheelbaseOverSpeed) {
  Iso8608Settings settings;
  settings.length_m = 400.0;
  settings.seed = 11;
  const auto road = std::make_shared<Iso8608Road>(settings);
  const double v = 13.9, wheelbase = 2.7;
  const WheelRoad wheels(road, v, wheelbase, 5.0);
  EXPECT_DOUBLE_EQ(wheels.rear_delay_s(), wheelbase / v);
  for (double t = 1.0; t < 20.0; t += 0.0137) {
    const auto now = wheels.heights(t);
    const auto before = wheels.heights(t - wheelbase / v);
    EXPECT_NEAR(now[rl], before[fl], 1e-12) << t;
    EXPECT_NEAR(now[rr], before[fr], 1e-12) << t;
    EXPECT_EQ(now[fl], road->height(Track::left, 5.0 + v * t));
    EXPECT_EQ(now[fr], road->height(Track::right, 5.0 + v * t));
  }
}

TEST(WheelRoad, FrontalBumpHitsAllWheelsLateralBumpOnlyTheLeft) {
  const auto road = make_road_profile({BumpSegment{10.0, 5.0, 0.05, TrackSelection::both},
                                       BumpSegment{40.0, 5.0, 0.05, TrackSelection::left}});
  const double v = 20.0, wheelbase = 2.5;
  const WheelRoad wheels(road, v, wheelbase);
  const double t_front = 12.5 / v;  // front axle at the middle of the first bump
  auto z = wheels.heights(t_front);
  EXPECT_DOUBLE_EQ(z[fl], 0.05);
  EXPECT_DOUBLE_EQ(z[fr], 0.05);
  EXPECT_EQ(z[rl], 0.0);  // rear axle at 10.0 m: the start of the bump
  z = wheels.heights(t_front + wheelbase / v);
  EXPECT_NEAR(z[rl], 0.05, 1e-12);
  EXPECT_NEAR(z[rr], 0.05, 1e-12);
  const double t_lateral = 42.5 / v;
  z = wheels.heights(t_lateral);
  EXPECT_DOUBLE_EQ(z[fl], 0.05);
  EXPECT_EQ(z[fr], 0.0);
  z = wheels.heights(t_lateral + wheelbase / v);
  EXPECT_NEAR(z[rl], 0.05, 1e-12);
  EXPECT_EQ(z[rr], 0.0);
}

// d z / dt = v dz/dx: on a cosine bump h/2 (1 - cos(2 pi s / l)) the rate is v h pi / l sin(2 pi s / l).
TEST(WheelRoad, RatesAreSpeedTimesSlope) {
  const auto road = std::make_shared<CosineBump>(0.0, 4.0, 0.05, TrackSelection::both);
  const double v = 10.0;
  const WheelRoad wheels(road, v, 2.0);
  const double t = 1.0 / v;  // s = 1 m, where the slope is largest
  const double expected = v * 0.05 * std::acos(-1.0) / 4.0;
  EXPECT_NEAR(wheels.rates(t)[fl], expected, 1e-6 * expected);
  EXPECT_EQ(wheels.rates(t)[rl], 0.0);  // rear axle still before the bump
}

TEST(WheelRoad, RejectsBadArguments) {
  const auto road = std::make_shared<CosineBump>(0.0, 4.0, 0.05, TrackSelection::both);
  EXPECT_THROW(WheelRoad(nullptr, 10.0, 2.5), std::invalid_argument);
  EXPECT_THROW(WheelRoad(road, -1.0, 2.5), std::invalid_argument);
  EXPECT_THROW(WheelRoad(road, 10.0, 0.0), std::invalid_argument);
  EXPECT_THROW(WheelRoad(road, NAN, 2.5), std::invalid_argument);
}
