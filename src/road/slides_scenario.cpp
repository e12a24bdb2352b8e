#include "semiactive/road/slides_scenario.hpp"

namespace semiactive::road {

SlidesScenarioRoad slides_scenario_road() {
  SlidesScenarioRoad scenario;
  scenario.segments.push_back(
      BumpSegment{.start_m = 20.0, .length_m = 5.0, .height_m = 0.05, .tracks = TrackSelection::both});
  scenario.segments.push_back(
      BumpSegment{.start_m = 80.0, .length_m = 5.0, .height_m = 0.05, .tracks = TrackSelection::left});
  return scenario;
}

}  // namespace semiactive::road
