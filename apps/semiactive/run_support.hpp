#pragma once
/// Shared by the commands that run one scenario at a time: the library's run (run::run_scenario,
/// run::save_run) with a progress line on stderr.
#include <filesystem>
#include <string>

#include "semiactive/run/run_files.hpp"

namespace semiactive::apps {

struct RunOutput {
  metrics::ClosedLoopMetrics metrics;
  std::filesystem::path csv, json;
};

/// The output folder of a run: `given` (checked: a folder or nothing yet, in a folder that exists), or
/// when empty out/<scenario name>, `out` made in the working folder when missing (the program's default).
std::filesystem::path output_folder(const std::string& given, const std::string& scenario_name);

/// Runs `controller` on the scenario, writes <out>/<controller>.csv and .json; progress on stderr.
/// `options` may bring its own estimator and controller factories (empty: the scenario's estimator, whose
/// observer gain is designed once per process, and the named law).
RunOutput run_and_save(const sim::Scenario& scenario, const std::string& controller,
                       const std::filesystem::path& out, sim::RunOptions options = {});

}  // namespace semiactive::apps
