// RMS, peak, mean and percentiles on samples with known answers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

#include "semiactive/metrics/percentiles.hpp"
#include "semiactive/metrics/signal_statistics.hpp"

using namespace semiactive::metrics;

namespace {
std::vector<double> sine(double amplitude, double f_hz, double fs_hz, double duration_s,
                         double offset = 0.0) {
  std::vector<double> x(static_cast<std::size_t>(std::llround(duration_s * fs_hz)));
  for (std::size_t i = 0; i < x.size(); ++i)
    x[i] =
        offset + amplitude * std::sin(2.0 * std::numbers::pi * f_hz * static_cast<double>(i) / fs_hz + 0.3);
  return x;
}
}  // namespace

// Over a whole number of periods the sampled mean square of A sin is exactly A^2 / 2.
TEST(SignalStatistics, RmsOfSineIsAmplitudeOverSqrt2) {
  EXPECT_NEAR(rms(sine(0.7, 3.0, 1000.0, 2.0)), 0.7 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(rms(sine(2.5, 13.0, 200.0, 1.0)), 2.5 / std::sqrt(2.0), 1e-12);
}

TEST(SignalStatistics, PeakIsLargestMagnitudeAndMeanIsAverage) {
  const std::vector<double> x{1.0, -4.0, 2.0, 3.0};
  EXPECT_DOUBLE_EQ(peak(x), 4.0);
  EXPECT_DOUBLE_EQ(mean(x), 0.5);
  EXPECT_DOUBLE_EQ(rms(x), std::sqrt(30.0 / 4.0));
  EXPECT_NEAR(mean(sine(1.0, 5.0, 1000.0, 1.0, 0.25)), 0.25, 1e-12);
}

TEST(SignalStatistics, EmptySignalThrows) {
  const std::vector<double> empty;
  EXPECT_THROW(rms(empty), std::invalid_argument);
  EXPECT_THROW(peak(empty), std::invalid_argument);
  EXPECT_THROW(mean(empty), std::invalid_argument);
}

// 1..100 in random order: type-7 percentiles are 1 + p/100 * 99.
TEST(Percentiles, LinearInterpolationBetweenOrderStatistics) {
  std::vector<double> x(100);
  for (int i = 0; i < 100; ++i) x[static_cast<std::size_t>(i)] = i + 1.0;
  std::shuffle(x.begin(), x.end(), std::mt19937_64(3));
  const auto p = percentiles(x);
  EXPECT_DOUBLE_EQ(p.p50, 50.5);
  EXPECT_DOUBLE_EQ(p.p99, 99.01);
  EXPECT_DOUBLE_EQ(p.max, 100.0);
  EXPECT_DOUBLE_EQ(percentile(x, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(percentile(x, 25.0), 25.75);
  const std::vector<double> single{4.2};
  EXPECT_DOUBLE_EQ(percentile(single, 99.0), 4.2);
}

TEST(Percentiles, RejectsBadInput) {
  const std::vector<double> x{1.0, 2.0};
  EXPECT_THROW(percentile(x, 101.0), std::invalid_argument);
  EXPECT_THROW(percentile(x, -1.0), std::invalid_argument);
  EXPECT_THROW(percentiles(std::vector<double>{}), std::invalid_argument);
  EXPECT_THROW(percentiles(std::vector<double>{1.0, NAN}), std::invalid_argument);
}
