#pragma once
/// A study file (data/study/study.toml): which scenarios, which controllers, how the report shows them.
/// Every key but `controllers` and `[[scenario]].file` is optional:
///
///   [study]
///   name, description
///   controllers = [...]          requested laws, in table order; those `semiactive list` lacks are skipped
///   estimation = "auto"          "auto" (the observer when this program has it, else the true state)
///                                | "observer" (an error when absent) | "true-state"
///   jobs = 2                     runs at the same time (runs of one controller never overlap)
///   reference = "passive"        the row the changes are computed against
///   time_series = [...]          controllers of the time plots (default passive, clipped-mpc, lpv-mpc)
///   road_estimate_controller     whose run shows the road estimate (default lpv-mpc)
///   time_series_scenario         scenario of the time plots (default: the first)
///   psd_scenario                 scenario of the PSD figure (default: the first with an ISO road)
///   fronts = [...]               sweep files (relative to the study file) run after the scenarios into
///                                <out>/fronts/<sweep name>/: the comfort/handling fronts of the report
///   [limit]                      the clairvoyant limit of each scenario (docs/limit.md), run after the
///                                scenarios at the study's duration into <out>/limit/<scenario>/
///                                (limit.json, front.json, ...): absent, no limit is run
///   points = 3                   front points (lambda = 0, then log-spaced over 0.1 .. 1000), in [2, 50]
///   max_iterations = 40          SCP iterations per start, >= 1
///   starts = [...]               laws whose sequences start the SCP (default: every real-time law)
///   refined_starts = 1           besides passive, how many of the best starts SCP refines, >= 0
///   [[scenario]]
///   file                         scenario TOML, relative to the study file
///   duration                     [s], overrides the file's (to keep the study short)
///   exclude = [...]              controllers not run on this scenario (with `exclude_reason`)
///   handling = "roll_rms"        the handling index of the comfort/handling chart: "roll_rms", "pitch_rms"
///                                or "tyre_load_rms_ratio" (a metrics key)
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace semiactive::study {

enum class EstimationChoice { automatic, observer, true_state };

struct StudyScenario {
  std::filesystem::path file;
  std::optional<double> duration_s;
  std::vector<std::string> exclude;
  std::string exclude_reason;
  std::string handling = "roll_rms";
};

/// The study's `[limit]` table (docs/limit.md).
struct StudyLimit {
  int points = 3;
  int max_iterations = 40;
  std::vector<std::string> starts;  ///< empty: every real-time law
  int refined_starts = 1;
  std::string comfort_weighting = "wk";  ///< "wk" or "flat" (limit::ComfortWeighting)
};

struct StudyConfig {
  std::filesystem::path file;
  std::string name = "reference";
  std::string description;
  std::vector<std::string> controllers;
  EstimationChoice estimation = EstimationChoice::automatic;
  int jobs = 2;
  std::string reference = "passive";
  std::vector<std::string> time_series = {"passive", "clipped-mpc", "lpv-mpc"};
  std::string road_estimate_controller = "lpv-mpc";
  std::string time_series_scenario;
  std::string psd_scenario;
  std::vector<std::filesystem::path> fronts;
  std::optional<StudyLimit> limit;  ///< absent: the study runs no limit
  std::vector<StudyScenario> scenarios;
};

/// Reads and checks a study file; throws with "file: key: reason" (unknown keys are errors).
StudyConfig load_study_config(const std::filesystem::path& file);

}  // namespace semiactive::study
