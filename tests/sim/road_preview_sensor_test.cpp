#include "semiactive/sim/road_preview_sensor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "semiactive/road/cosine_bump.hpp"

namespace semiactive::sim {
namespace {

constexpr double kTs = 0.005, kSpeed = 20.0, kWheelbase = 2.7;

road::WheelRoad bump_road() {
  return road::WheelRoad(std::make_shared<road::CosineBump>(10.0, 2.0, 0.05, road::TrackSelection::left),
                         kSpeed, kWheelbase);
}

TEST(RoadPreviewSensor, GivesEveryWheelsRoadOverThePeriodsItReaches) {
  const road::WheelRoad road = bump_road();
  RoadPreviewSettings s;
  s.distance_m = 6.0;
  s.delay_s = 0.05;  // 1 m of travel: 5 m ahead measured, 50 periods of 0.1 m
  const RoadPreviewSensor sensor(road, s, kTs, 100);
  EXPECT_EQ(sensor.reach_periods(), 51);
  control::RoadPreview p;
  const double t = 0.3;  // front axle at 6 m, the bump 4-6 m ahead
  sensor.measure(t, p);
  ASSERT_EQ(p.periods, 51);
  ASSERT_EQ(p.heights.cols(), 100);
  for (int j = 0; j < p.periods; ++j) {
    const model::CornerValues truth = road.heights(t + j * kTs);
    for (int c = 0; c < 4; ++c) ASSERT_NEAR(p.heights(c, j), truth[c], 1e-12) << j << " " << c;
  }
  EXPECT_GT(p.heights.row(0).leftCols(p.periods).maxCoeff(), 0.04);  // the bump is seen ahead
  for (int j = p.periods; j < 100; ++j) EXPECT_TRUE(std::isnan(p.heights(0, j)));
}

TEST(RoadPreviewSensor, NoiseIsFixedPerProfilePointWithTheGivenSpread) {
  const road::WheelRoad road = bump_road();
  RoadPreviewSettings s;
  s.distance_m = 10.0;
  s.noise_m = 0.002;
  s.spacing_m = kSpeed * kTs;  // a profile point per period of travel
  const RoadPreviewSensor sensor(road, s, kTs, 100);
  control::RoadPreview a, b;
  sensor.measure(1.0, a);
  sensor.measure(1.0 + 10 * kTs, b);  // 10 periods later the same points are 10 columns nearer
  double sum = 0.0, sum_sq = 0.0;
  int count = 0;
  for (int j = 10; j < a.periods; ++j) {
    ASSERT_NEAR(a.heights(1, j), b.heights(1, j - 10), 1e-12);
    const double e = a.heights(1, j) - road.heights(1.0 + j * kTs)[1];
    sum += e;
    sum_sq += e * e;
    ++count;
  }
  const double sd = std::sqrt(sum_sq / count - std::pow(sum / count, 2));
  EXPECT_NEAR(sd, 0.002, 0.0006);
}

TEST(RoadPreviewSensor, RejectsSettingsOutOfRange) {
  const road::WheelRoad road = bump_road();
  RoadPreviewSettings s;
  EXPECT_THROW(RoadPreviewSensor(road, s, kTs, 10), std::invalid_argument);  // no distance
  s.distance_m = 5.0;
  s.noise_m = -1.0;
  EXPECT_THROW(RoadPreviewSensor(road, s, kTs, 10), std::invalid_argument);
}

}  // namespace
}  // namespace semiactive::sim
