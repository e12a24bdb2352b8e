#include "semiactive/sweep/sweep.hpp"

#include <algorithm>
#include <chrono>
#include <map>
#include <mutex>
#include <optional>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "semiactive/metrics/simulation_log.hpp"
#include "semiactive/sim/scenario.hpp"
#include "semiactive/sweep/folder_lock.hpp"
#include "semiactive/sweep/sweep_results.hpp"

namespace semiactive::sweep {

namespace {

std::string describe(const SweepRun& run) {
  std::string text = "run " + std::to_string(run.index) + " (" + run.scenario_label + " / " + run.controller;
  for (const sim::ScenarioOverride& o : run.overrides) text += ", " + o.key() + " = " + o.value_text();
  return text + ")";
}

/// Sets up every run; throws one message with the first few failures.
void check_runs(const SweepSpec& spec, const std::vector<SweepRun>& runs, unsigned threads) {
  std::mutex mutex;
  std::vector<std::pair<std::size_t, std::string>> errors;
  parallel_for(threads, runs.size(), [&](std::size_t i) {
    try {
      (void)check_sweep_run(runs[i]);
    } catch (const std::exception& e) {
      const std::lock_guard<std::mutex> lock(mutex);
      errors.emplace_back(i, e.what());
    }
  });
  if (errors.empty()) return;
  std::sort(errors.begin(), errors.end());
  // One line per distinct reason (a bad value usually fails every run it is in), with its first run.
  std::vector<std::string> reasons;
  std::map<std::string, std::pair<std::size_t, std::size_t>> first_and_count;
  for (const auto& [run, reason] : errors) {
    auto [it, fresh] = first_and_count.try_emplace(reason, run, 0);
    ++it->second.second;
    if (fresh) reasons.push_back(reason);
  }
  constexpr std::size_t shown = 8;
  std::string message = spec.file.string() + ": " + std::to_string(errors.size()) + " of " +
                        std::to_string(runs.size()) + " runs cannot be set up (nothing was run):";
  for (std::size_t k = 0; k < std::min(shown, reasons.size()); ++k) {
    const auto [run, count] = first_and_count.at(reasons[k]);
    message += "\n  " + reasons[k] + "\n    in " + describe(runs[run]) +
               (count > 1 ? " and " + std::to_string(count - 1) + " other runs" : "");
  }
  if (reasons.size() > shown)
    message += "\n  ... and " + std::to_string(reasons.size() - shown) + " other reasons";
  throw std::invalid_argument(message);
}

/// DIR/sweep.json: what the results are of, for the plots (each scenario's handling index) and for a
/// reader of the CSV.
nlohmann::json manifest(const SweepSpec& spec, std::size_t runs) {
  nlohmann::json scenarios = nlohmann::json::array();
  for (std::size_t i = 0; i < spec.scenarios.size(); ++i) {
    const sim::Scenario s = sim::load_scenario(spec.scenarios[i]);
    scenarios.push_back({{"label", spec.scenario_labels[i]},
                         {"file", spec.scenarios[i].string()},
                         {"name", s.name},
                         {"handling", handling_metric(s)}});
  }
  return {{"name", spec.name},      {"sweep_file", spec.file.string()}, {"runs", runs},
          {"scenarios", scenarios}, {"controllers", spec.controllers},  {"varied_keys", spec.varied_keys()}};
}

}  // namespace

std::string handling_metric(const sim::Scenario& scenario) {
  for (const road::RoadSegment& segment : scenario.road) {
    if (std::holds_alternative<road::IsoSegment>(segment)) return "tyre_load_rms_ratio";
  }
  return "roll_rms";
}

SweepSummary run_sweep(const SweepSpec& spec, const std::filesystem::path& out, SweepExecutor& executor,
                       const SweepOptions& options) {
  SweepSummary summary;
  summary.results = out / "results.csv";
  const std::vector<SweepRun> runs = expand_runs(spec);
  summary.runs = runs.size();
  const std::vector<std::string> keys = spec.varied_keys();
  const std::vector<std::string> columns = result_columns(keys);

  // The folder is locked before its results are read: no other sweep appends while this one decides
  // what is done. A folder that does not exist yet is made (and locked) once the runs are checked.
  std::optional<FolderLock> lock;
  if (std::filesystem::is_directory(out)) lock.emplace(out);
  const auto has_results = [&] {
    return std::filesystem::exists(summary.results) && std::filesystem::file_size(summary.results) > 0;
  };
  if (!options.resume && has_results()) {
    throw std::invalid_argument(
        summary.results.string() +
        ": already exists; pass --resume to continue that sweep, or use another --out");
  }
  ResumedResults resumed = read_resumable_results(summary.results, columns, runs, keys);
  summary.dropped = resumed.dropped;
  std::vector<SweepRun> todo;
  for (const SweepRun& r : runs) {
    if (!resumed.ids.contains(r.id)) todo.push_back(r);
  }
  summary.skipped = runs.size() - todo.size();

  check_runs(spec, todo, executor.concurrency());
  if (options.validated) options.validated(runs.size(), summary.skipped);

  if (!lock) {
    files::make_output_folder(out, "--out");
    lock.emplace(out);
    if (has_results())  // another sweep made the folder and wrote into it meanwhile, and has ended
      throw std::invalid_argument(summary.results.string() +
                                  ": appeared while this sweep was being set up; pass --resume, or use "
                                  "another --out");
  }
  // Only the rows kept stay: cut, damaged, foreign and duplicated rows go before the new ones come.
  if (!resumed.dropped.empty()) files::write_file_atomically(summary.results, resumed.text);
  files::write_file_atomically(out / "sweep.json", manifest(spec, runs.size()).dump(2));
  SweepResultsWriter writer(summary.results, columns);
  SweepProgress progress;
  progress.total = todo.size();
  const auto start = std::chrono::steady_clock::now();
  executor.execute(todo, [&](const SweepResult& result) {
    writer.append(result_row(runs.at(result.index), result, keys));
    ++progress.done;
    if (!result.error.empty()) ++progress.failed;
    progress.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    progress.remaining_s = progress.elapsed_s / static_cast<double>(progress.done) *
                           static_cast<double>(progress.total - progress.done);
    if (options.progress) options.progress(progress);
  });
  summary.done = progress.done;
  summary.failed = progress.failed;
  summary.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace semiactive::sweep
