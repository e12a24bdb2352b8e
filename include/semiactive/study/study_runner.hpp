#pragma once
/// Runs a study: every scenario of the study file with every requested controller this program knows,
/// `jobs` runs at a time (the runs of one controller in order, never overlapping), each run's CSV log and
/// JSON summary under <out>/<scenario>/ (run::save_run), then the front sweeps into <out>/fronts/, and
/// the manifest <out>/study.json that the report (python/study_report.py) reads beside the runs.
#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "semiactive/study/study_config.hpp"

namespace semiactive::study {

struct StudyHooks {
  /// One line of progress (no newline); may be empty.
  std::function<void(const std::string&)> progress;
  /// Polled between runs: true stops the study (the runs under way finish, no new one starts, the
  /// manifest says so). May be empty.
  std::function<bool()> stop_requested;
};

struct StudyOutcome {
  nlohmann::json manifest;  ///< as written to <out>/study.json
  std::size_t runs_done = 0, runs_total = 0;
  bool interrupted = false;  ///< stopped by stop_requested; manifest["interrupted"] says where
  double simulation_wall_time_s = 0.0;
};

/// Throws std::runtime_error (before any run) when no requested controller exists or the observer is
/// required and absent, and (after all runs, listing them) when a run failed or its results are not finite.
StudyOutcome run_study(const StudyConfig& config, const std::filesystem::path& out,
                       const StudyHooks& hooks = {});

}  // namespace semiactive::study
