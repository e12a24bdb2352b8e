// ISO 8608 random road: spectrum against the standard, reproducibility, independence of the tracks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "semiactive/metrics/welch_psd.hpp"
#include "semiactive/road/iso8608_road.hpp"

using namespace semiactive::road;

namespace {

Iso8608Settings long_road(RoadClass road_class, std::uint64_t seed) {
  Iso8608Settings s;
  s.road_class = road_class;
  s.seed = seed;
  s.length_m = 3000.0;
  s.spacing_m = 0.02;  // Nyquist 25 cycles/m, above the 10 cycles/m band edge
  s.min_frequency = 0.01;
  s.max_frequency = 10.0;
  return s;
}

// Correlation coefficient of the first differences (the slopes) of two equally long sequences.
// For G_d ~ n^-2 the slope spectrum is flat (white), so the ~1e5 slope samples are nearly
// independent and the coefficient of two independent roads is ~N(0, 1/N): |rho| << 0.02.
double slope_correlation(const std::vector<double>& a, const std::vector<double>& b) {
  double saa = 0.0, sbb = 0.0, sab = 0.0;
  for (std::size_t i = 1; i < a.size(); ++i) {
    const double da = a[i] - a[i - 1];
    const double db = b[i] - b[i - 1];
    saa += da * da;
    sbb += db * db;
    sab += da * db;
  }
  return sab / std::sqrt(saa * sbb);
}

}  // namespace

TEST(Iso8608Road, ClassReferenceValues) {
  EXPECT_DOUBLE_EQ(iso8608_reference_psd(RoadClass::A), 16e-6);
  EXPECT_DOUBLE_EQ(iso8608_reference_psd(RoadClass::B), 64e-6);
  EXPECT_DOUBLE_EQ(iso8608_reference_psd(RoadClass::C), 256e-6);
  EXPECT_DOUBLE_EQ(iso8608_reference_psd(RoadClass::D), 1024e-6);
  EXPECT_DOUBLE_EQ(iso8608_reference_psd(RoadClass::H), 16e-6 * 16384.0);
  EXPECT_DOUBLE_EQ(iso8608_psd(RoadClass::C, 0.2), 64e-6);  // (n/n0)^-2 = 1/4
  EXPECT_EQ(road_class_from_string("c"), RoadClass::C);
  EXPECT_EQ(to_string(RoadClass::F), "F");
  EXPECT_THROW(road_class_from_string("I"), std::invalid_argument);
}

// Welch (Hann, 50 % overlap, 8192-sample = 164 m segments) over a 3 km road; the estimate averaged
// over each octave band [n, 2n) from 0.05 to 10 cycles/m must be within a factor 1.25 of the target
// averaged over the same bins (the random error over ~35 averaged segments is a few percent; the
// tolerance covers that and leakage at the low edge). Classes A and D.
TEST(Iso8608Road, PsdMatchesTargetInOctaveBands) {
  for (const auto road_class : {RoadClass::A, RoadClass::D}) {
    const Iso8608Road road(long_road(road_class, 42));
    for (const auto track : {Track::left, Track::right}) {
      const auto& z = road.samples(track);
      const auto psd = semiactive::metrics::welch_psd(z, 1.0 / road.settings().spacing_m, 8192);
      for (double lo = 0.05; lo < 10.0; lo *= 2.0) {
        const double hi = std::min(2.0 * lo, 10.0);
        double target = 0.0;
        int bins = 0;
        for (std::size_t k = 0; k < psd.frequency.size(); ++k)
          if (psd.frequency[k] >= lo && psd.frequency[k] < hi) {
            target += iso8608_psd(road_class, psd.frequency[k]);
            ++bins;
          }
        ASSERT_GT(bins, 0);
        target /= bins;
        const double estimate = semiactive::metrics::band_average(psd, lo, hi);
        EXPECT_GT(estimate / target, 1.0 / 1.25)
            << "class " << to_string(road_class) << " band [" << lo << ", " << hi << ")";
        EXPECT_LT(estimate / target, 1.25)
            << "class " << to_string(road_class) << " band [" << lo << ", " << hi << ")";
      }
    }
  }
}

// The variance equals the integral of the target PSD over the band, sum G_d(n_k) dn, exactly
// (by construction, no fade): checks the amplitude sqrt(2 G dn) of every harmonic.
TEST(Iso8608Road, VarianceEqualsIntegratedTargetPsd) {
  auto settings = long_road(RoadClass::C, 7);
  settings.length_m = 8190.5 * 0.02;  // 8192 grid points = one FFT period: the mean square is exact
  const Iso8608Road road(settings);
  double expected = 0.0;
  const double dn = road.frequency_step();
  for (double k = std::ceil(settings.min_frequency / dn - 1e-9); k * dn <= settings.max_frequency + 1e-12;
       k += 1)
    expected += iso8608_psd(RoadClass::C, k * dn) * dn;
  const auto& z = road.samples(Track::left);
  double mean_square = 0.0;
  for (double v : z) mean_square += v * v;
  mean_square /= static_cast<double>(z.size());
  EXPECT_NEAR(mean_square / expected, 1.0, 1e-9);
}

TEST(Iso8608Road, ReproducibleWithSameSeedDifferentWithAnother) {
  auto settings = long_road(RoadClass::C, 123);
  settings.length_m = 500.0;
  const Iso8608Road a(settings), b(settings);
  settings.seed = 124;
  const Iso8608Road c(settings);
  for (const auto track : {Track::left, Track::right}) {
    EXPECT_EQ(a.samples(track), b.samples(track));  // bit for bit
    EXPECT_LT(std::abs(slope_correlation(a.samples(track), c.samples(track))), 0.02);
  }
  for (double x = 0.0; x <= 500.0; x += 0.37) EXPECT_EQ(a.height(Track::left, x), b.height(Track::left, x));
}

TEST(Iso8608Road, LeftAndRightTracksAreIndependent) {
  const Iso8608Road road(long_road(RoadClass::C, 9));
  const auto& left = road.samples(Track::left);
  const auto& right = road.samples(Track::right);
  EXPECT_LT(std::abs(slope_correlation(left, right)), 0.02);
  EXPECT_NEAR(slope_correlation(left, left), 1.0, 1e-12);
}

TEST(Iso8608Road, InterpolatesTheGridAndIsZeroOutside) {
  auto settings = long_road(RoadClass::B, 5);
  settings.start_m = 50.0;
  settings.length_m = 200.0;
  const Iso8608Road road(settings);
  const auto& z = road.samples(Track::right);
  EXPECT_DOUBLE_EQ(road.height(Track::right, 50.0 + 10 * 0.02), z[10]);
  EXPECT_NEAR(road.height(Track::right, 50.0 + 10.5 * 0.02), 0.5 * (z[10] + z[11]), 1e-15);
  EXPECT_EQ(road.height(Track::right, 49.99), 0.0);
  EXPECT_EQ(road.height(Track::left, 250.01), 0.0);
}

TEST(Iso8608Road, FadeInStartsFromZeroSmoothly) {
  auto settings = long_road(RoadClass::D, 3);
  settings.length_m = 300.0;
  settings.fade_in_m = 5.0;
  const Iso8608Road faded(settings);
  settings.fade_in_m = 0.0;
  const Iso8608Road raw(settings);
  EXPECT_EQ(faded.height(Track::left, 0.0), 0.0);
  // Within the fade the height is the raw height times the ramp; after it they agree.
  EXPECT_NEAR(faded.height(Track::left, 2.5), 0.5 * raw.height(Track::left, 2.5), 1e-15);
  EXPECT_DOUBLE_EQ(faded.height(Track::left, 6.0), raw.height(Track::left, 6.0));
  // The first step of the faded road is far smaller than the raw road's first value.
  double raw_peak = 0.0;
  for (double v : raw.samples(Track::left)) raw_peak = std::max(raw_peak, std::abs(v));
  EXPECT_LT(std::abs(faded.samples(Track::left)[1]), 1e-3 * raw_peak);
}

TEST(Iso8608Road, RejectsBadSettingsNamingTheField) {
  auto check = [](Iso8608Settings s, const std::string& field) {
    try {
      Iso8608Road road(s);
      ADD_FAILURE() << "no exception for " << field;
    } catch (const std::invalid_argument& error) {
      EXPECT_NE(std::string(error.what()).find(field), std::string::npos) << error.what();
    }
  };
  Iso8608Settings s;
  s.length_m = -1.0;
  check(s, "length_m");
  s = {};
  s.spacing_m = 0.0;
  check(s, "spacing_m");
  s = {};
  s.max_frequency = 60.0;  // Nyquist of the 0.01 m grid is 50 cycles/m
  check(s, "max_frequency");
  s = {};
  s.fade_in_m = -1.0;
  check(s, "fade_in_m");
}
