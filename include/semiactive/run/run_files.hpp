#pragma once
/// The files of one run: <dir>/<controller>.csv (the log at the rate the scenario's [plant] log asks for)
/// and <dir>/<controller>.json {"configuration", "metrics", "wall_time_s"}, each written atomically.
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "semiactive/run/closed_loop_run.hpp"

namespace semiactive::run {

struct RunFiles {
  std::filesystem::path csv, json;
};

/// The configuration that produced a run, as JSON: scenario, vehicle, rates, sensors, estimation and the
/// controller with its [controllers.<name>] settings.
nlohmann::json run_configuration_json(const sim::Scenario& scenario, const std::string& controller);

/// The run's JSON summary, as save_run writes it.
nlohmann::json run_summary_json(const sim::Scenario& scenario, const std::string& controller,
                                const RunRecord& record);

/// Writes the run's CSV log and JSON summary into `dir` (created when missing).
RunFiles save_run(const sim::Scenario& scenario, const std::string& controller, const RunRecord& record,
                  const std::filesystem::path& dir);

/// The JSON paths ("metrics.rms_heave_acceleration") of the numbers of `j` that are not finite (nlohmann
/// writes NaN and Inf as null, so nulls count too). Empty when every number is finite.
std::vector<std::string> non_finite_fields(const nlohmann::json& j, const std::string& path = "");

/// Throws std::runtime_error "what: results are not finite: fields" when non_finite_fields(j) is not empty,
/// so that a run whose results hold NaN does not pass for a result.
void require_finite_results(const nlohmann::json& j, const std::string& what);

}  // namespace semiactive::run
