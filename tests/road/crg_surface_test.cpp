// OpenCRG surfaces against closed-form heights: a plane, a cosine bump across the lane, a banked and
// sloped section; NaN filling, the border modes across the road and the border smoothing.
#include "semiactive/road/crg_surface.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <stdexcept>

using namespace semiactive::road;

namespace {

/// A grid of nu cross sections every du from u0 and the long sections `v`, heights from f(u, v).
CrgData grid(double u0, double du, std::size_t nu, std::vector<double> v,
             const std::function<double(double, double)>& f) {
  CrgData d;
  d.u_start = u0;
  d.u_increment = du;
  d.v = std::move(v);
  for (std::size_t i = 0; i < nu; ++i)
    for (const double vj : d.v) d.z.push_back(f(u0 + du * static_cast<double>(i), vj));
  return d;
}

}  // namespace

TEST(CrgSurface, BilinearInterpolationIsExactOnAPlane) {
  // A plane is bilinear: the interpolation reproduces it anywhere, on an uneven v grid too.
  const auto plane = [](double u, double v) { return 0.01 + 0.002 * u - 0.03 * v; };
  const CrgSurface s(grid(-5.0, 0.25, 81, {-1.5, -0.9, -0.2, 0.0, 0.7, 1.5}, plane));
  for (double u = -5.0; u <= 15.0; u += 0.37)
    for (double v = -1.5; v <= 1.5; v += 0.11)
      EXPECT_NEAR(s.height(u, v), plane(u, v), 1e-12) << u << " " << v;
  EXPECT_DOUBLE_EQ(s.u_end(), 15.0);
}

TEST(CrgSurface, InterpolatesLinearlyBetweenCellsOfACosineBumpAcrossTheLane) {
  // h(v) = 0.5 H (1 - cos(2 pi (v - v_a) / w)) on [v_a, v_a + w], constant in u: on the grid exact, between
  // long sections the chord (linear in v), whose distance from the curve is at most H pi^2 dv^2 / (2 w^2)...
  // and the interpolation must reproduce the chord exactly.
  const double H = 0.04, va = -0.5, w = 1.0;
  const auto bump = [&](double, double v) {
    return v < va || v > va + w ? 0.0 : 0.5 * H * (1.0 - std::cos(2.0 * std::numbers::pi * (v - va) / w));
  };
  std::vector<double> v;
  for (int j = 0; j <= 30; ++j) v.push_back(-1.5 + 0.1 * j);
  const CrgSurface s(grid(0.0, 0.5, 11, v, bump));
  for (std::size_t j = 0; j + 1 < v.size(); ++j) {
    EXPECT_NEAR(s.height(2.2, v[j]), bump(0.0, v[j]), 1e-15);
    const double mid = 0.5 * (v[j] + v[j + 1]);
    EXPECT_NEAR(s.height(3.7, mid), 0.5 * (bump(0.0, v[j]) + bump(0.0, v[j + 1])), 1e-15);
    EXPECT_NEAR(s.height(3.7, mid), bump(0.0, mid),
                H * std::pow(std::numbers::pi * 0.1 / w, 2) / 2.0 + 1e-15);
  }
  EXPECT_NEAR(s.height(1.0, 0.0), H, 1e-15);  // the crest, on a long section
}

TEST(CrgSurface, SlopeAndBankingAddTheReferenceLineElevationAndTheCrossSlope) {
  // A flat grid on a line climbing at 3 % then 5 %, banked from 0 to 4 % (left side up): z = z_ref(u) + b(u)
  // v.
  CrgData d = grid(0.0, 1.0, 21, {-1.5, 0.0, 1.5}, [](double, double) { return 0.0; });
  d.start_z = 2.0;
  d.slope.assign(21, 0.0);
  d.banking.assign(21, 0.0);
  for (std::size_t i = 1; i < 21; ++i) d.slope[i] = i <= 10 ? 0.03 : 0.05;
  for (std::size_t i = 0; i < 21; ++i) d.banking[i] = 0.002 * static_cast<double>(i);
  d.slope[0] = std::nan("");  // unused by the format
  const CrgSurface s(d);
  const auto z_ref = [](double u) { return 2.0 + (u <= 10.0 ? 0.03 * u : 0.3 + 0.05 * (u - 10.0)); };
  for (double u = 0.0; u <= 20.0; u += 0.3)
    for (const double v : {-1.5, -0.4, 0.0, 1.1, 1.5})
      EXPECT_NEAR(s.height(u, v), z_ref(u) + 0.002 * u * v, 1e-12);
}

TEST(CrgSurface, ModifiersScaleTheGridSlopeAndBankingAndShiftTheSurface) {
  CrgData d = grid(0.0, 1.0, 3, {-1.0, 1.0}, [](double u, double) { return 0.01 * u; });
  d.slope = {0.0, 0.1, 0.1};
  d.banking = {0.2, 0.2, 0.2};
  d.modifiers.scale_z_grid = 2.0;
  d.modifiers.scale_slope = 0.5;
  d.modifiers.scale_banking = 3.0;
  d.modifiers.offset_z = -1.0;
  const CrgSurface s(d);
  EXPECT_NEAR(s.height(1.5, 0.5), 2.0 * 0.015 + 0.5 * 0.1 * 1.5 + 3.0 * 0.2 * 0.5 - 1.0, 1e-12);
}

TEST(CrgSurface, FillsNaNAtTheBordersAsTheModifiersSay) {
  CrgData d = grid(0.0, 1.0, 2, {-1.0, 0.0, 1.0, 2.0}, [](double, double v) { return 0.1 * v; });
  d.z[0] = std::nan("");                               // row 0, v = -1
  d.z[7] = std::nan("");                               // row 1, v = 2
  d.z[6] = std::nan("");                               // row 1, v = 1
  EXPECT_THROW(CrgSurface{d}, std::invalid_argument);  // no GRID_NAN_MODE: an error
  d.modifiers.nan_mode = CrgNanMode::hold;
  d.modifiers.nan_offset = 0.5;
  const CrgSurface hold(d);
  EXPECT_DOUBLE_EQ(hold.data().at(0, 0), 0.0 + 0.5);  // the last valid value of the row (v = 0) plus offset
  EXPECT_DOUBLE_EQ(hold.data().at(1, 2), 0.0 + 0.5);
  EXPECT_DOUBLE_EQ(hold.data().at(1, 3), 0.0 + 0.5);
  d.modifiers.nan_mode = CrgNanMode::zero;
  d.modifiers.nan_offset = 0.0;
  d.z[4] = 0.3;  // row 1, v = -1: valid
  const CrgSurface zero(d);
  EXPECT_DOUBLE_EQ(zero.data().at(1, 3), 0.0);
  EXPECT_DOUBLE_EQ(zero.data().at(1, 0), 0.3);
}

TEST(CrgSurface, RefusesNaNBetweenValidHeightsAndRowsWithoutAny) {
  CrgData d = grid(0.0, 1.0, 2, {-1.0, 0.0, 1.0}, [](double, double) { return 0.0; });
  d.modifiers.nan_mode = CrgNanMode::hold;
  d.z[1] = std::nan("");
  try {
    CrgSurface{d};
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("between valid heights"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("cross section 1"), std::string::npos) << e.what();
  }
  d.z[0] = d.z[1] = d.z[2] = std::nan("");
  EXPECT_THROW(CrgSurface{d}, std::invalid_argument);
}

TEST(CrgSurface, RefusesCrossSectionsThatRoundingMakesOne) {
  // An increment below the resolution of a double at u_start: the cross sections would share their u (and
  // a file written from them would not read back, as the fuzzer found).
  const CrgData d = grid(1.1e47, 1.0, 8, {-1.0, 0.0, 1.0}, [](double, double) { return 0.0; });
  try {
    CrgSurface{d};
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("below the resolution of u"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(CrgSurface{grid(1.1e6, 1.0, 8, {-1.0, 0.0, 1.0}, [](double, double) { return 0.0; })});
}

TEST(CrgSurface, BorderModesSayWhatLiesBeyondTheLongSections) {
  CrgData d = grid(0.0, 1.0, 2, {-1.0, 0.0, 1.0}, [](double, double v) { return v * v; });
  d.options.border_offset_v = 0.01;
  d.options.border_mode_v = CrgBorderMode::zero;
  EXPECT_DOUBLE_EQ(CrgSurface(d).height(0.5, 1.5), 0.01);
  d.options.border_mode_v = CrgBorderMode::hold;
  EXPECT_DOUBLE_EQ(CrgSurface(d).height(0.5, 1.5), 1.01);
  d.options.border_mode_v = CrgBorderMode::repeat;
  EXPECT_DOUBLE_EQ(CrgSurface(d).height(0.5, 1.5), 0.5 + 0.01);  // v = 1.5 -> -0.5: between -1 and 0
  d.options.border_mode_v = CrgBorderMode::mirror;
  EXPECT_DOUBLE_EQ(CrgSurface(d).height(0.5, 1.5), 0.5 + 0.01);  // v = 1.5 -> 0.5: between 0 and 1
  EXPECT_DOUBLE_EQ(CrgSurface(d).height(0.5, -1.25), 0.75 + 0.01);
  d.options.border_mode_v.reset();
  EXPECT_EQ(CrgSurface(d).border_mode_v(), CrgBorderMode::none);
  EXPECT_DOUBLE_EQ(CrgSurface(d).height(0.5, 0.5), 0.5);
}

TEST(CrgSurface, BorderSmoothingRampsTheHeightsAtBothEnds) {
  CrgData d = grid(0.0, 1.0, 11, {-1.0, 1.0}, [](double, double) { return 0.1; });
  d.options.smooth_begin_m = 2.0;
  d.options.smooth_end_m = 4.0;
  const CrgSurface s(d);
  EXPECT_DOUBLE_EQ(s.height(0.0, 0.0), 0.0);
  EXPECT_DOUBLE_EQ(s.height(1.0, 0.0), 0.05);
  EXPECT_DOUBLE_EQ(s.height(5.0, 0.0), 0.1);
  EXPECT_DOUBLE_EQ(s.height(9.0, 0.0), 0.025);
}

TEST(CrgSurface, HeadingAtTheCrossSectionsIsTheMeanOfTheSegmentsAndContinuous) {
  CrgData d = grid(0.0, 1.0, 4, {-1.0, 1.0}, [](double, double) { return 0.0; });
  const double pi = std::numbers::pi;
  d.heading = {std::nan(""), pi - 0.1, -pi + 0.1, -pi + 0.3};  // crosses +-pi
  const CrgSurface s(d);
  ASSERT_EQ(s.section_heading().size(), 4u);
  EXPECT_NEAR(s.section_heading()[0], pi - 0.1, 1e-12);
  EXPECT_NEAR(s.section_heading()[1], pi, 1e-12);
  EXPECT_NEAR(s.section_heading()[2], pi + 0.2, 1e-12);
  EXPECT_NEAR(s.section_heading()[3], pi + 0.3, 1e-12);
}
