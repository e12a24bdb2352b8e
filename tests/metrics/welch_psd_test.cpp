// Welch PSD on signals with known spectra.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

#include "semiactive/metrics/welch_psd.hpp"

using namespace semiactive::metrics;

// White noise of variance s^2 sampled at fs has the one-sided density 2 s^2 / fs. 2^18 samples,
// 1024-sample segments (511 averages): the band average is within 3 % (random error ~0.3 %).
TEST(WelchPsd, WhiteNoiseDensityIsTwiceVarianceOverFs) {
  const double sigma = 2.0, fs = 100.0;
  std::mt19937_64 generator(17);
  std::normal_distribution<double> noise(0.0, sigma);
  std::vector<double> x(1 << 18);
  for (auto& v : x) v = noise(generator);
  const auto psd = welch_psd(x, fs, 1024);
  ASSERT_EQ(psd.frequency.size(), 513u);
  EXPECT_DOUBLE_EQ(psd.frequency[1], fs / 1024.0);
  EXPECT_DOUBLE_EQ(psd.frequency.back(), fs / 2.0);
  EXPECT_NEAR(band_average(psd, 1.0, 49.0) / (2.0 * sigma * sigma / fs), 1.0, 0.03);
}

// Parseval: the density of A sin integrates to A^2 / 2 (the Hann window's spread included), and the
// largest bin is the sine's frequency. Within 1 %.
TEST(WelchPsd, SineIntegratesToItsMeanSquare) {
  const double amplitude = 0.3, f = 12.5, fs = 200.0;
  std::vector<double> x(1 << 16);
  for (std::size_t i = 0; i < x.size(); ++i)
    x[i] = amplitude * std::sin(2.0 * std::numbers::pi * f * static_cast<double>(i) / fs);
  const auto psd = welch_psd(x, fs, 512);
  double integral = 0.0;
  std::size_t peak_bin = 0;
  for (std::size_t k = 0; k < psd.density.size(); ++k) {
    integral += psd.density[k] * fs / 512.0;
    if (psd.density[k] > psd.density[peak_bin]) peak_bin = k;
  }
  EXPECT_NEAR(integral / (amplitude * amplitude / 2.0), 1.0, 0.01);
  EXPECT_DOUBLE_EQ(psd.frequency[peak_bin], f);
}

TEST(WelchPsd, RejectsBadInput) {
  const std::vector<double> x(100, 0.0);
  EXPECT_THROW(welch_psd(x, 100.0, 256), std::invalid_argument);  // shorter than a segment
  EXPECT_THROW(welch_psd(x, 0.0, 32), std::invalid_argument);
  EXPECT_THROW(welch_psd(x, 100.0, 4), std::invalid_argument);
  EXPECT_TRUE(std::isnan(band_average(welch_psd(x, 100.0, 32), 60.0, 70.0)));
}
