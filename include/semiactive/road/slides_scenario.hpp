#pragma once
/// The road of the source slides' simulation study: straight road, constant speed, a frontal bump
/// (all wheels: heave and pitch) then a lateral bump (left wheels only: roll).
#include <vector>

#include "semiactive/road/road_segment.hpp"

namespace semiactive::road {

/// The slides do not give the numbers; these are our choice, realistic for a road hump on a
/// sedan and documented here:
/// - speed 20 m/s (72 km/h), front axle at x = 0 at t = 0;
/// - frontal bump: 5 cm high, 5 m long, both tracks, starting at 20 m (front wheels on it
///   at t = 1.0-1.25 s; at 20 m/s the 5 m bump lasts 0.25 s, one period of a 4 Hz cosine,
///   between the body modes at ~1-1.5 Hz and wheel hop at ~10 Hz);
/// - lateral bump: 5 cm high, 5 m long, left track only, starting at 80 m (front-left wheel at
///   t = 4.0-4.25 s), far enough after the first for the body to settle;
/// - duration 7 s (the rear wheels leave the second bump at ~4.4 s for L ~ 2.7 m).
struct SlidesScenarioRoad {
  double speed_mps = 20.0;            ///< constant speed [m/s]
  double front_axle_start_m = 0.0;    ///< front-axle distance at t = 0 [m]
  double duration_s = 7.0;            ///< suggested simulation length [s]
  std::vector<RoadSegment> segments;  ///< frontal bump then lateral bump
};

/// The preset above.
SlidesScenarioRoad slides_scenario_road();

}  // namespace semiactive::road
