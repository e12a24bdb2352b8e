#pragma once
/// The parts of a study's manifest (study.json) that describe its set-up: the vehicle, and each scenario
/// with its road, damper, sensors and the controllers it excludes.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "semiactive/road/road_segment.hpp"
#include "semiactive/sim/scenario.hpp"
#include "semiactive/study/study_config.hpp"

namespace semiactive::study {

/// The road's segments: type, start and length [m], and per type the bump's height and tracks or the
/// ISO road's seed.
nlohmann::json road_json(const std::vector<road::RoadSegment>& road);

/// One scenario as the study ran it (`scenario`, with the study's duration) and as its file gives it
/// (`entry`, `file_duration_s` the file's own duration [s]); `excluded` lists the controllers of the study
/// it was not run with.
nlohmann::json scenario_manifest_json(const sim::Scenario& scenario, const StudyScenario& entry,
                                      double file_duration_s, const std::vector<std::string>& excluded);

}  // namespace semiactive::study
