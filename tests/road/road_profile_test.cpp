// Cosine bumps, segment specs, the factory and the slides' preset.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "semiactive/road/composite_road.hpp"
#include "semiactive/road/cosine_bump.hpp"
#include "semiactive/road/road_segment.hpp"
#include "semiactive/road/slides_scenario.hpp"

using namespace semiactive::road;

namespace {
std::string message_of(const std::vector<RoadSegment>& segments) {
  try {
    make_road_profile(segments);
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  return "";
}
}  // namespace

TEST(CosineBump, PeakAndLengthAsSpecified) {
  const CosineBump bump(10.0, 4.0, 0.05, TrackSelection::both);
  EXPECT_DOUBLE_EQ(bump.height(Track::left, 12.0), 0.05);  // peak at the middle
  EXPECT_DOUBLE_EQ(bump.height(Track::left, 10.0), 0.0);
  EXPECT_NEAR(bump.height(Track::left, 14.0), 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(bump.height(Track::left, 9.999), 0.0);
  EXPECT_DOUBLE_EQ(bump.height(Track::left, 14.001), 0.0);
  EXPECT_NEAR(bump.height(Track::left, 11.0), 0.025, 1e-15);  // half height at a quarter length
  // Never above the peak, never negative, over a fine sweep.
  double maximum = 0.0;
  for (double x = 9.0; x <= 15.0; x += 1e-3) {
    const double z = bump.height(Track::left, x);
    EXPECT_GE(z, 0.0);
    maximum = std::max(maximum, z);
  }
  EXPECT_NEAR(maximum, 0.05, 1e-9);
  // Support = exactly the stated length: heights > 1e-12 only inside [10, 14].
  EXPECT_DOUBLE_EQ(bump.start_m(), 10.0);
  EXPECT_DOUBLE_EQ(bump.end_m(), 14.0);
}

TEST(CosineBump, FrontalBumpIsEqualOnBothTracks) {
  const CosineBump bump(0.0, 5.0, 0.05, TrackSelection::both);
  for (double x = -1.0; x <= 6.0; x += 0.01)
    EXPECT_EQ(bump.height(Track::left, x), bump.height(Track::right, x));
}

TEST(CosineBump, LateralBumpIsZeroOnTheRight) {
  const CosineBump left(0.0, 5.0, 0.05, TrackSelection::left);
  const CosineBump right(0.0, 5.0, 0.05, TrackSelection::right);
  for (double x = -1.0; x <= 6.0; x += 0.01) {
    EXPECT_EQ(left.height(Track::right, x), 0.0);
    EXPECT_EQ(right.height(Track::left, x), 0.0);
  }
  EXPECT_DOUBLE_EQ(left.height(Track::left, 2.5), 0.05);
  EXPECT_DOUBLE_EQ(right.height(Track::right, 2.5), 0.05);
}

TEST(CosineBump, RejectsBadFieldsNamingThem) {
  EXPECT_THROW(CosineBump(0.0, 0.0, 0.05, TrackSelection::both), std::invalid_argument);
  EXPECT_THROW(CosineBump(0.0, 1.0, NAN, TrackSelection::both), std::invalid_argument);
  try {
    CosineBump(0.0, -2.0, 0.05, TrackSelection::both);
    FAIL();
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("length_m"), std::string::npos) << error.what();
  }
}

TEST(CompositeRoad, SumsOverlappingSegments) {
  const auto road = make_road_profile({BumpSegment{0.0, 4.0, 0.05, TrackSelection::both},
                                       BumpSegment{0.0, 4.0, 0.02, TrackSelection::left},
                                       BumpSegment{10.0, 2.0, -0.01, TrackSelection::right}});
  EXPECT_NEAR(road->height(Track::left, 2.0), 0.07, 1e-15);
  EXPECT_NEAR(road->height(Track::right, 2.0), 0.05, 1e-15);
  EXPECT_NEAR(road->height(Track::right, 11.0), -0.01, 1e-15);
  EXPECT_EQ(road->height(Track::left, 11.0), 0.0);
  EXPECT_DOUBLE_EQ(road->start_m(), 0.0);
  EXPECT_DOUBLE_EQ(road->end_m(), 12.0);
}

TEST(CompositeRoad, EmptyListIsFlat) {
  const auto road = make_road_profile({});
  EXPECT_EQ(road->height(Track::left, 3.0), 0.0);
  EXPECT_EQ(road->height(Track::right, -3.0), 0.0);
}

TEST(RoadSegment, ValidationNamesSegmentAndField) {
  const auto bump = message_of({BumpSegment{0.0, 5.0, 0.05, TrackSelection::both},
                                BumpSegment{0.0, -1.0, 0.05, TrackSelection::both}});
  EXPECT_NE(bump.find("road segment 1"), std::string::npos) << bump;
  EXPECT_NE(bump.find("'bump'"), std::string::npos) << bump;
  EXPECT_NE(bump.find("length_m"), std::string::npos) << bump;

  IsoSegment iso;
  iso.spacing_m = 0.1;
  iso.max_frequency = 10.0;  // above the grid's Nyquist frequency of 5 cycles/m
  const auto nyquist = message_of({iso});
  EXPECT_NE(nyquist.find("road segment 0"), std::string::npos) << nyquist;
  EXPECT_NE(nyquist.find("max_frequency"), std::string::npos) << nyquist;

  IsoSegment fades;
  fades.length_m = 8.0;
  fades.min_frequency = 0.5;
  fades.fade_in_m = 5.0;
  fades.fade_out_m = 5.0;
  EXPECT_NE(message_of({fades}).find("fade_in_m + fade_out_m"), std::string::npos);

  IsoSegment too_short;
  too_short.length_m = 50.0;  // min_frequency 0.01 cycles/m needs 100 m
  EXPECT_NE(message_of({too_short}).find("min_frequency"), std::string::npos);

  EXPECT_NE(message_of({CsvSegment{"", 0.0}}).find("path"), std::string::npos);
  EXPECT_NE(message_of({BumpSegment{INFINITY, 1.0, 0.05, TrackSelection::both}}).find("start_m"),
            std::string::npos);
}

TEST(RoadSegment, CsvSegmentIsShiftedByItsStart) {
  const auto road = make_road_profile({CsvSegment{"data/roads/example_road.csv", 100.0}});
  EXPECT_DOUBLE_EQ(road->start_m(), 100.0);
  EXPECT_DOUBLE_EQ(road->end_m(), 150.0);
  EXPECT_NEAR(road->height(Track::left, 120.0), 0.04, 1e-12);    // left plateau
  EXPECT_NEAR(road->height(Track::right, 122.0), -0.03, 1e-12);  // bottom of the right dip
}

TEST(SlidesScenarioRoad, FrontalBumpThenLateralBump) {
  const auto scenario = slides_scenario_road();
  ASSERT_EQ(scenario.segments.size(), 2u);
  const auto road = make_road_profile(scenario.segments);
  const auto& first = std::get<BumpSegment>(scenario.segments[0]);
  const auto& second = std::get<BumpSegment>(scenario.segments[1]);
  EXPECT_LT(first.start_m + first.length_m, second.start_m);
  const double mid1 = first.start_m + 0.5 * first.length_m;
  const double mid2 = second.start_m + 0.5 * second.length_m;
  EXPECT_DOUBLE_EQ(road->height(Track::left, mid1), first.height_m);
  EXPECT_DOUBLE_EQ(road->height(Track::right, mid1), first.height_m);
  EXPECT_DOUBLE_EQ(road->height(Track::left, mid2), second.height_m);
  EXPECT_EQ(road->height(Track::right, mid2), 0.0);
  // Both bumps are met within the suggested duration, rear wheels included (L up to 3.5 m).
  EXPECT_GT(scenario.speed_mps * scenario.duration_s, second.start_m + second.length_m + 3.5);
}
