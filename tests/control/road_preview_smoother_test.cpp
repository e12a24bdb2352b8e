// The smoother of the look-ahead profile against the random walk in white noise it is designed for: it
// estimates the road's increment variance and the sensor's noise, comes within a few percent of the
// fixed-interval smoother that knows both, and leaves a clean profile as it is.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "../support/allocation_counter.hpp"
#include "semiactive/control/road_preview_smoother.hpp"

namespace semiactive::control {
namespace {

constexpr int kColumns = 61;

/// A road that is a random walk of increment variance q per column, under four wheels, moving one column a
/// period, read with white noise of variance r: the profile of each period and the true heights.
struct NoisyRoad {
  NoisyRoad(double q, double r, unsigned seed)
      : rng(seed), step(0.0, std::sqrt(q)), noise(0.0, std::sqrt(r)) {
    truth.resize(4, 4000);
    reading.resize(4, 4000);
    for (int c = 0; c < 4; ++c) {
      double h = 0.0;
      for (int i = 0; i < truth.cols(); ++i) {
        h += step(rng);
        truth(c, i) = h;
        reading(c, i) = h + noise(rng);
      }
    }
    preview.heights.resize(4, kColumns);
    preview.periods = kColumns;
  }
  void at(int k) { preview.heights = reading.middleCols(k, kColumns); }
  std::mt19937 rng;
  std::normal_distribution<double> step, noise;
  Eigen::MatrixXd truth, reading;
  RoadPreview preview;
};

/// Mean square error of the heights against the truth at period k (a plain loop: GCC 12 warns falsely in
/// Eigen's AVX-512 reduction kernel).
template <typename Heights>
double error(const Heights& h, const NoisyRoad& road, int k) {
  double sum = 0.0;
  for (int j = 0; j < kColumns; ++j)
    for (int c = 0; c < 4; ++c) sum += std::pow(h(c, j) - road.truth(c, k + j), 2);
  return sum / (4.0 * kColumns);
}

TEST(RoadPreviewSmoother, EstimatesTheRoadAndTheNoiseAndRemovesMostOfTheNoise) {
  // ISO 8608 class A at 100 km/h read by a 2 mm sensor: q = (0.66 mm)^2 a period, r = (2 mm)^2.
  const double q = 4.4e-7, r = 4e-6;
  NoisyRoad road(q, r, 11);
  RoadPreviewSmoother smoother(0.003, kColumns);  // the stated noise is an upper bound: 3 mm
  double smoothed = 0.0, raw = 0.0;
  int counted = 0;
  for (int k = 0; k < 3000; ++k) {
    road.at(k);
    smoother.smooth(road.preview, kColumns);
    if (k < 500) continue;  // the estimates settle (time constant 100 periods)
    smoothed += error(smoother.heights(), road, k);
    raw += error(road.preview.heights, road, k);
    ++counted;
  }
  EXPECT_NEAR(smoother.increment_variance(), q, 0.3 * q);
  EXPECT_NEAR(smoother.noise_variance(), r, 0.1 * r);
  EXPECT_NEAR(raw / counted, r, 0.05 * r);
  // The RTS smoother of a random walk with q / r = 0.11 leaves about a third of the noise's variance inside
  // the horizon (less in the middle, more at its ends).
  EXPECT_LT(smoothed / counted, 0.4 * r);
}

TEST(RoadPreviewSmoother, MatchesTheSmootherThatKnowsTheVariances) {
  const double q = 4.4e-7, r = 4e-6;
  NoisyRoad road(q, r, 12);
  RoadPreviewSmoother estimating(0.002, kColumns);
  double estimated = 0.0, known = 0.0;
  for (int k = 0; k < 2000; ++k) {
    road.at(k);
    estimating.smooth(road.preview, kColumns);
    if (k < 500) continue;
    estimated += error(estimating.heights(), road, k);
    // The same recursions with the true q and r (written out here: forward filter, RTS pass).
    Eigen::MatrixXd xf(4, kColumns), xs(4, kColumns);
    Eigen::VectorXd p(kColumns), pm(kColumns);
    xf.col(0) = road.preview.heights.col(0);
    p(0) = r;
    for (int j = 1; j < kColumns; ++j) {
      pm(j) = p(j - 1) + q;
      const double g = pm(j) / (pm(j) + r);
      xf.col(j) = xf.col(j - 1) + g * (road.preview.heights.col(j) - xf.col(j - 1));
      p(j) = (1 - g) * pm(j);
    }
    xs.col(kColumns - 1) = xf.col(kColumns - 1);
    for (int j = kColumns - 2; j >= 0; --j)
      xs.col(j) = xf.col(j) + p(j) / pm(j + 1) * (xs.col(j + 1) - xf.col(j));
    known += error(xs, road, k);
  }
  EXPECT_LT(estimated, 1.05 * known);
}

TEST(RoadPreviewSmoother, LeavesAProfileAsItIsWithoutNoise) {
  NoisyRoad road(1e-6, 0.0, 13);
  RoadPreviewSmoother smoother(0.002, kColumns);
  for (int k = 0; k < 300; ++k) {
    road.at(k);
    smoother.smooth(road.preview, kColumns);
  }
  // The estimated noise is what the sampling error of the mean squares leaves (under 2 % of q): the heights
  // stay within a tenth of the road's own step of one column (1 mm).
  EXPECT_LT(smoother.noise_variance(), 0.02 * 1e-6);
  EXPECT_LT((smoother.heights() - road.preview.heights).cwiseAbs().maxCoeff(), 1e-4);
  RoadPreviewSmoother off(0.0, kColumns);
  off.smooth(road.preview, kColumns);
  EXPECT_EQ(off.heights(), road.preview.heights);
}

TEST(RoadPreviewSmoother, DoesNotAllocateAndRefusesABadNoise) {
  NoisyRoad road(4.4e-7, 4e-6, 14);
  RoadPreviewSmoother smoother(0.002, kColumns);
  road.at(0);
  smoother.smooth(road.preview, kColumns);
  const testing::AllocationCounter counter;
  for (int k = 1; k < 50; ++k) {
    road.preview.heights.col(0) = road.reading.col(k);  // in place: the test's own buffer does not move
    smoother.smooth(road.preview, kColumns);
  }
  EXPECT_EQ(counter.allocations(), 0u);
  EXPECT_THROW(RoadPreviewSmoother(-0.001, kColumns), std::invalid_argument);
  EXPECT_THROW(RoadPreviewSmoother(std::nan(""), kColumns), std::invalid_argument);
}

}  // namespace
}  // namespace semiactive::control
