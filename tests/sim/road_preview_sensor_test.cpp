#include "semiactive/sim/road_preview_sensor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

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
  s.resampling = PreviewResampling::point;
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
  s.resampling = PreviewResampling::point;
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

TEST(RoadPreviewSensor, AColumnIsTheProfilesMeanOverItsPeriodsTravel) {
  // The mean resampling against the point profile averaged by the midpoint rule over the period's travel
  // (the front axle moves by v dt in a time dt: the point sensor read at t + dt gives the profile there).
  const road::WheelRoad road = bump_road();
  RoadPreviewSettings s;
  s.distance_m = 8.0;
  s.noise_m = 0.002;
  const RoadPreviewSensor mean(road, s, kTs, 60);
  s.resampling = PreviewResampling::point;
  const RoadPreviewSensor point(road, s, kTs, 60);
  const double t = 0.25;  // front axle at 5 m: the bump 5-7 m ahead
  control::RoadPreview column, sample;
  mean.measure(t, column);
  constexpr int kSubsteps = 400;
  Eigen::Matrix<double, 4, Eigen::Dynamic> average = Eigen::Matrix<double, 4, Eigen::Dynamic>::Zero(4, 60);
  for (int i = 0; i < kSubsteps; ++i) {
    point.measure(t + ((i + 0.5) / kSubsteps - 0.5) * kTs, sample);
    average += sample.heights / kSubsteps;
  }
  ASSERT_EQ(column.periods, mean.reach_periods());
  double largest = 0.0;
  EXPECT_EQ(column.periods, 60);
  for (int j = 0; j < column.periods; ++j) {
    for (int c = 0; c < 4; ++c) {
      ASSERT_NEAR(column.heights(c, j), average(c, j), 1e-8) << j << " " << c;
      largest = std::max(largest, std::abs(column.heights(c, j)));
    }
  }
  EXPECT_GT(largest, 0.04);  // the bump is in it
}

TEST(RoadPreviewSensor, TheMeanOfAColumnCarriesTheNoiseOfTheProfilePointsItCovers) {
  // 100 km/h: 2.78 profile points of 5 cm a period. The noise a column keeps, sum_i w_i^2 of the weights of
  // the points' hat functions over the window, computed here by quadrature and averaged over the window's
  // phase against the points, against the spread of the columns on a flat stretch.
  constexpr double kFast = 100.0 / 3.6, kNoise = 0.01;
  const road::WheelRoad road(std::make_shared<road::CosineBump>(10.0, 2.0, 0.05, road::TrackSelection::left),
                             kFast, kWheelbase);
  RoadPreviewSettings s;
  s.distance_m = 30.0;
  s.noise_m = kNoise;
  const double window = kFast * kTs / s.spacing_m;  // in points
  double expected = 0.0;
  constexpr int kPhases = 200, kNodes = 4000;
  for (int p = 0; p < kPhases; ++p) {
    const double a = (p + 0.5) / kPhases;
    std::vector<double> w(8, 0.0);
    for (int k = 0; k < kNodes; ++k) {
      const double x = a + (k + 0.5) / kNodes * window;
      const int i = static_cast<int>(std::floor(x));
      w[static_cast<std::size_t>(i)] += (1.0 - (x - i)) / kNodes;
      w[static_cast<std::size_t>(i + 1)] += (x - i) / kNodes;
    }
    for (double wi : w) expected += wi * wi / kPhases;
  }
  const double expected_sd = kNoise * std::sqrt(expected);
  auto spread = [&](PreviewResampling r) {
    s.resampling = r;
    const RoadPreviewSensor sensor(road, s, kTs, 300);
    control::RoadPreview p;
    double sum_sq = 0.0;
    int count = 0;
    for (int m = 0; m < 40; ++m) {  // front axle from 20 m on: the bump is behind both axles
      sensor.measure(1.0 + 0.5 * m, p);
      for (int j = 0; j < p.periods; ++j) {
        for (int c = 0; c < 4; ++c) sum_sq += p.heights(c, j) * p.heights(c, j);
        count += 4;
      }
    }
    return std::sqrt(sum_sq / count);
  };
  const double mean_sd = spread(PreviewResampling::mean), point_sd = spread(PreviewResampling::point);
  EXPECT_NEAR(mean_sd, expected_sd, 0.04 * expected_sd);
  EXPECT_NEAR(expected_sd / kNoise, 0.55, 0.01);                        // as the header says
  EXPECT_NEAR(point_sd, kNoise * std::sqrt(2.0 / 3.0), 0.04 * kNoise);  // (1 - f)^2 + f^2 over f
}

TEST(RoadPreviewSensor, RejectsSettingsOutOfRange) {
  const road::WheelRoad road = bump_road();
  RoadPreviewSettings s;
  EXPECT_THROW(RoadPreviewSensor(road, s, kTs, 10), std::invalid_argument);  // no distance
  s.distance_m = 5.0;
  s.noise_m = -1.0;
  EXPECT_THROW(RoadPreviewSensor(road, s, kTs, 10), std::invalid_argument);
  s.noise_m = 0.0;
  s.spacing_m = 1e-5;  // a column would average thousands of points
  EXPECT_THROW(RoadPreviewSensor(road, s, kTs, 10), std::invalid_argument);
}

}  // namespace
}  // namespace semiactive::sim
