// ISO 2631-1 W_k: the analog weighting against the standard's table, the digital filter against it.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "semiactive/metrics/iso2631_weighting.hpp"
#include "semiactive/metrics/signal_statistics.hpp"

using namespace semiactive::metrics;

namespace {

struct TableRow {
  double f_hz;
  double factor_x1000;
};

// ISO 2631-1:1997 Table 3, W_k column (weighting factor x 1000 at the nominal one-third-octave
// frequencies), 0.1 to 160 Hz. The table gives 3 significant figures, i.e. +-0.5 % at worst.
constexpr TableRow kWkTable[] = {
    {0.1, 31.2}, {0.125, 48.6}, {0.16, 79.0},  {0.2, 121},    {0.25, 182},   {0.315, 263}, {0.4, 352},
    {0.5, 418},  {0.63, 459},   {0.8, 477},    {1.0, 482},    {1.25, 484},   {1.6, 494},   {2.0, 531},
    {2.5, 631},  {3.15, 804},   {4.0, 967},    {5.0, 1039},   {6.3, 1054},   {8.0, 1036},  {10.0, 988},
    {12.5, 902}, {16.0, 768},   {20.0, 636},   {25.0, 513},   {31.5, 405},   {40.0, 314},  {50.0, 246},
    {63.0, 186}, {80.0, 132},   {100.0, 88.7}, {125.0, 54.0}, {160.0, 28.5},
};

std::vector<double> sine(double amplitude, double f_hz, double fs_hz, double duration_s) {
  std::vector<double> x(static_cast<std::size_t>(std::llround(duration_s * fs_hz)));
  for (std::size_t i = 0; i < x.size(); ++i)
    x[i] = amplitude * std::sin(2.0 * std::numbers::pi * f_hz * static_cast<double>(i) / fs_hz);
  return x;
}

}  // namespace

// Tolerance 0.5 % relative (the table's rounding; our values agree to 0.3 % at worst, at 80 Hz).
TEST(Iso2631Weighting, AnalogMagnitudeMatchesStandardTable) {
  for (const auto& row : kWkTable)
    EXPECT_NEAR(1000.0 * wk_magnitude(row.f_hz), row.factor_x1000, 0.005 * row.factor_x1000)
        << row.f_hz << " Hz";
}

TEST(Iso2631Weighting, ShapeOfTheWeighting) {
  // Plateau ~ (f5/f6)^2 = 0.50 between 0.5 and 2 Hz, maximum ~1.05 near 6 Hz, unit-gain region 4-10 Hz.
  EXPECT_NEAR(wk_magnitude(1.0), 0.482, 0.002);
  EXPECT_GT(wk_magnitude(6.3), wk_magnitude(4.0));
  EXPECT_GT(wk_magnitude(6.3), wk_magnitude(10.0));
  EXPECT_LT(wk_magnitude(6.3), 1.06);
  EXPECT_LT(wk_magnitude(0.01), 1e-3);    // high-pass band limiting
  EXPECT_LT(wk_magnitude(1000.0), 1e-3);  // low-pass band limiting
}

// Digital (bilinear with pre-warped corners) against analog, fs = 1 kHz: within 2 % up to 63 Hz.
TEST(Iso2631Weighting, DigitalResponseFollowsAnalogAt1kHz) {
  const WkFilter filter(1000.0);
  for (const auto& row : kWkTable) {
    if (row.f_hz > 63.0) break;
    EXPECT_NEAR(filter.magnitude(row.f_hz) / wk_magnitude(row.f_hz), 1.0, 0.02) << row.f_hz << " Hz";
  }
}

// At the controller rate fs = 200 Hz the low-pass section is dropped; up to 16 Hz within 1 %.
TEST(Iso2631Weighting, DigitalResponseFollowsAnalogAt200HzBelow16Hz) {
  const WkFilter filter(200.0);
  for (const auto& row : kWkTable) {
    if (row.f_hz > 16.0) break;
    EXPECT_NEAR(filter.magnitude(row.f_hz) / wk_magnitude(row.f_hz), 1.0, 0.01) << row.f_hz << " Hz";
  }
}

// Weighted RMS of A sin(2 pi f t) = |W_k(f)| A / sqrt 2 within 2 %: 10 s settling then 20 s measured
// (a whole number of periods), fs = 1 kHz.
TEST(Iso2631Weighting, WeightedRmsOfSineIsWeightTimesRms) {
  const double fs = 1000.0, amplitude = 1.5;
  for (const double f : {0.5, 1.0, 2.0, 4.0, 6.3, 8.0, 16.0, 31.5, 63.0}) {
    const auto x = sine(amplitude, f, fs, 30.0);
    const double expected = wk_magnitude(f) * amplitude / std::sqrt(2.0);
    EXPECT_NEAR(weighted_rms(x, fs, 10.0) / expected, 1.0, 0.02) << f << " Hz";
  }
}

TEST(Iso2631Weighting, StreamingEqualsBatchAndResetRestarts) {
  const auto x = sine(1.0, 5.0, 500.0, 2.0);
  WkFilter filter(500.0);
  const auto batch = filter.apply(x);
  for (std::size_t i = 0; i < x.size(); ++i) ASSERT_DOUBLE_EQ(filter.step(x[i]), batch[i]);
  filter.reset();
  EXPECT_DOUBLE_EQ(filter.step(x[0]), batch[0]);
  EXPECT_DOUBLE_EQ(filter.step(x[1]), batch[1]);
}

TEST(Iso2631Weighting, StateSpaceFormFiltersAsTheCascade) {
  for (double fs : {1000.0, 200.0}) {
    const WkFilter filter(fs);
    const WkFilterStateSpace ss = filter.state_space();
    ASSERT_EQ(ss.A.rows(), fs == 1000.0 ? 8 : 6);  // at 200 Hz the band-limiting low-pass is left out
    std::vector<double> x(2000);
    for (std::size_t i = 0; i < x.size(); ++i)
      x[i] = std::sin(0.013 * static_cast<double>(i * i)) + (i == 7 ? 5.0 : 0.0);
    const std::vector<double> y = filter.apply(x);
    Eigen::VectorXd state = Eigen::VectorXd::Zero(ss.A.rows());
    double largest = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double out = ss.c.dot(state) + ss.d * x[i];
      state = ss.A * state + ss.b * x[i];
      EXPECT_NEAR(out, y[i], 1e-12 * (1.0 + std::fabs(y[i]))) << "sample " << i;
      largest = std::max(largest, std::fabs(y[i]));
    }
    EXPECT_GT(largest, 0.1);
  }
}

TEST(Iso2631Weighting, RejectsBadArguments) {
  EXPECT_THROW(WkFilter(40.0), std::invalid_argument);
  EXPECT_THROW(WkFilter(NAN), std::invalid_argument);
  const std::vector<double> x(100, 1.0);
  EXPECT_THROW(weighted_rms(x, 1000.0, 1.0), std::invalid_argument);  // nothing left after settling
  EXPECT_THROW(weighted_rms(x, 1000.0, -1.0), std::invalid_argument);
}
