#pragma once
/// The results of a sweep, DIR/results.csv: a header, then one row per run in the order runs finish.
/// Columns: run, run_id, scenario, scenario_file, controller, every varied key (empty where the key does
/// not apply to the run's controller), every metric key (metric_keys()), wall_time_s, error (empty for a
/// run that succeeded; its metrics are then empty). Rows are appended whole and flushed, so an interrupted
/// sweep leaves complete rows (and at most a cut last line, dropped on --resume).
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "semiactive/sweep/sweep_run.hpp"
#include "semiactive/sweep/sweep_task.hpp"

namespace semiactive::sweep {

/// The header of the results of a sweep with these varied keys.
std::vector<std::string> result_columns(const std::vector<std::string>& varied_keys);

/// One CSV line (with its newline) for a run and its result, fields quoted where they need it.
std::string result_row(const SweepRun& run, const SweepResult& result,
                       const std::vector<std::string>& varied_keys);

/// The run ids in an existing results file, after dropping a cut last line (from an interrupted write).
/// Throws std::runtime_error when the file's header is not `columns` (another sweep's results). Returns
/// nothing for a missing or empty file.
std::set<std::string> completed_run_ids(const std::filesystem::path& csv,
                                        const std::vector<std::string>& columns);

/// Appends rows to the results file, writing the header first when the file is new or empty.
class SweepResultsWriter {
 public:
  SweepResultsWriter(const std::filesystem::path& csv, const std::vector<std::string>& columns);
  /// Writes the line and flushes it. Not thread-safe: one caller at a time.
  void append(const std::string& row);

 private:
  std::filesystem::path path_;
  std::ofstream out_;
};

}  // namespace semiactive::sweep
