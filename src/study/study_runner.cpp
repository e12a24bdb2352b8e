#include "semiactive/study/study_runner.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

#include "semiactive/catalogue/controller_factory.hpp"
#include "semiactive/io/vehicle_json.hpp"
#include "semiactive/limit/limit_files.hpp"
#include "semiactive/limit/scenario_limit.hpp"
#include "semiactive/metrics/simulation_log.hpp"
#include "semiactive/realtime_catalogue/realtime_laws.hpp"
#include "semiactive/run/run_files.hpp"
#include "semiactive/sim/observer_estimator.hpp"
#include "semiactive/study/study_manifest.hpp"
#include "semiactive/sweep/sweep.hpp"
#include "semiactive/sweep/sweep_executor.hpp"
#include "semiactive/sweep/sweep_spec.hpp"

namespace semiactive::study {

namespace {

namespace fs = std::filesystem;

/// The 1-minute load average of the machine (from /proc/loadavg; -1 when unknown): the step times are
/// wall-clock times, inflated when other work competes for the cores.
double load_average() {
  std::ifstream f("/proc/loadavg");
  double load = -1.0;
  if (!(f >> load)) return -1.0;
  return load;
}

struct Task {
  std::size_t scenario;
  std::string controller;
};

std::string format(const char* pattern, auto... values) {
  char line[256];
  std::snprintf(line, sizeof line, pattern, values...);
  return line;
}

/// The observer when the program has it: builds one (its gain is designed once per process, so the runs
/// on that scenario reuse it). Empty when available, else why not.
std::string observer_unavailable_reason(const sim::Scenario& scenario) {
  sim::Scenario probe = scenario;
  probe.estimation = sim::Estimation::observer;
  try {
    const model::FullCarModel car(probe.vehicle);
    return sim::make_state_estimator(probe, car) ? "" : "no observer was built";
  } catch (const std::exception& e) {
    return e.what();
  }
}

/// Runs the study's front sweeps (already loaded and checked) into <out>/fronts/<name>; their folders for
/// the manifest.
nlohmann::json run_fronts(const StudyConfig& config, const std::vector<sweep::SweepSpec>& fronts,
                          const fs::path& out, const StudyHooks& hooks) {
  nlohmann::json list = nlohmann::json::array();
  if (!fronts.empty()) files::make_output_folder(out / "fronts", "study");
  for (std::size_t i = 0; i < fronts.size(); ++i) {
    const sweep::SweepSpec& spec = fronts[i];
    const fs::path dir = out / "fronts" / spec.name;
    fs::remove_all(dir);
    sweep::ThreadPoolExecutor executor(static_cast<unsigned>(config.jobs));
    sweep::SweepOptions options;
    options.progress = [&](const sweep::SweepProgress& p) {
      if (hooks.progress && (p.done == p.total || p.done % 10 == 0))
        hooks.progress(format("study: fronts %s: %zu / %zu runs", spec.name.c_str(), p.done, p.total));
    };
    const sweep::SweepSummary summary = sweep::run_sweep(spec, dir, executor, options);
    if (hooks.progress)
      hooks.progress(format("study: fronts %s: %zu runs in %.1f s (%zu failed)", spec.name.c_str(),
                            summary.done, summary.wall_time_s, summary.failed));
    list.push_back({{"name", spec.name},
                    {"file", config.fronts[i].string()},
                    {"dir", (fs::path("fronts") / spec.name).string()},
                    {"runs", summary.runs},
                    {"failed", summary.failed}});
  }
  return list;
}

/// The settings of the limit for the study's `[limit]` table.
limit::ScenarioLimitSettings limit_settings(const StudyLimit& l) {
  limit::ScenarioLimitSettings settings;
  settings.scp.max_iterations = l.max_iterations;
  settings.start_laws = l.starts;
  settings.refined_starts = l.refined_starts;
  settings.scp.comfort_weighting =
      limit::comfort_weighting_from(l.comfort_weighting, "limit.comfort_weighting");
  return settings;
}

/// Checks the `[limit]` table before any run: its starts must be real-time laws of this program.
void check_limit(const StudyConfig& config) {
  if (!config.limit) return;
  std::set<std::string> realtime;
  for (const auto& c : realtime_catalogue::realtime_controller_catalogue()) realtime.insert(c.name);
  realtime.insert("passive");
  for (const std::string& law : config.limit->starts)
    if (!realtime.contains(law))
      throw std::invalid_argument(config.file.string() + ": limit.starts: '" + law +
                                  "' is not a real-time law of this program (see `semiactive list`)");
  limit::check(limit_settings(*config.limit).scp);
}

/// The clairvoyant limit of each scenario, as the study ran it (its duration), into <out>/limit/<name>/:
/// limit.json (the front's point of best comfort at passive's road holding or better), front.json and
/// front.csv, limit-commands.csv. One entry a scenario for the manifest, with its wall time.
nlohmann::json run_limits(const StudyConfig& config, const std::vector<sim::Scenario>& scenarios,
                          const fs::path& out, const StudyHooks& hooks,
                          const std::function<bool()>& stop_requested) {
  nlohmann::json list = nlohmann::json::array();
  if (!config.limit) return list;
  const StudyLimit& l = *config.limit;
  const std::vector<double> weights = limit::front_weights(l.points);
  for (const sim::Scenario& scenario : scenarios) {
    if (stop_requested()) break;
    const auto start = std::chrono::steady_clock::now();
    const fs::path rel = fs::path("limit") / scenario.name;
    fs::remove_all(out / rel);
    files::make_output_folder(out / "limit", "study");
    files::make_output_folder(out / rel, "study");
    const limit::ScenarioLimitProblem problem(scenario, limit_settings(l), [&](const std::string& line) {
      if (hooks.progress) hooks.progress("study: limit " + scenario.name + ": " + line);
    });
    const std::vector<limit::ScenarioLimit> front = limit::limit_front(problem, weights);
    // As `semiactive limit --front`: the point of best comfort at a road holding no worse than passive's.
    const limit::ScenarioLimit& chosen = limit::best_comfort_at_passive_road_holding(problem, front);
    run::require_finite_results(limit::limit_to_json(problem, chosen)["metrics"], scenario.name + " / limit");
    const limit::LimitFiles files = limit::save_limit(out / rel, problem, chosen, front);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const nlohmann::json f = limit::front_to_json(problem, front);
    if (hooks.progress)
      hooks.progress(format("study: limit %s: %d points in %.1f s, at passive's road holding %s",
                            scenario.name.c_str(), l.points, wall,
                            f["at_passive_road_holding"].dump().c_str()));
    list.push_back({{"scenario", scenario.name},
                    {"duration_s", scenario.duration_s},
                    {"dir", rel.string()},
                    {"json", (rel / files.json.filename()).string()},
                    {"front_json", (rel / files.front_json.filename()).string()},
                    {"commands", (rel / files.commands.filename()).string()},
                    {"points", l.points},
                    {"max_iterations", l.max_iterations},
                    {"starts", problem.law_names()},
                    {"refined_starts", l.refined_starts},
                    {"comfort_weighting", l.comfort_weighting},
                    {"wall_time_s", wall}});
  }
  return list;
}

/// The requested controllers this program has, in the study's order, and those it has not.
struct ControllerChoice {
  std::vector<std::string> run, skipped;
};

ControllerChoice choose_controllers(const StudyConfig& config,
                                    const std::function<void(const std::string&)>& say) {
  std::set<std::string> known;
  for (const auto& c : catalogue::controller_catalogue()) known.insert(c.name);
  ControllerChoice choice;
  for (const std::string& c : config.controllers)
    (known.contains(c) ? choice.run : choice.skipped).push_back(c);
  for (const std::string& c : choice.skipped)
    say("study: controller '" + c + "' is not in this program (see `semiactive list`): skipped");
  if (choice.run.empty()) throw std::runtime_error("study: none of the requested controllers is available");
  return choice;
}

/// The scenarios as the study runs them (with its duration), and the durations their files give.
struct StudyScenarios {
  std::vector<sim::Scenario> scenarios;
  std::vector<double> file_durations;  // [s], the manifest's: before the study's own duration
};

StudyScenarios load_scenarios(const StudyConfig& config) {
  StudyScenarios loaded;
  for (const StudyScenario& s : config.scenarios) {
    sim::Scenario sc = sim::load_scenario(s.file);
    loaded.file_durations.push_back(sc.duration_s);
    if (s.duration_s) sc.duration_s = *s.duration_s;
    loaded.scenarios.push_back(std::move(sc));
  }
  return loaded;
}

/// What the limit refuses (a run too long for it, faults) fails the study before any run.
void check_limit_scenarios(const StudyConfig& config, const std::vector<sim::Scenario>& scenarios) {
  for (std::size_t i = 0; config.limit && i < scenarios.size(); ++i) {
    const sim::Scenario& sc = scenarios[i];
    if (sc.steps() > limit::kMaxLimitPeriods || !sc.faults.empty())
      throw std::invalid_argument(
          config.file.string() + ": limit: scenario[" + std::to_string(i) + "] (" + sc.name + ", " +
          sc.file.string() + ") " +
          (sc.faults.empty()
               ? "has " + std::to_string(sc.steps()) + " control periods; the limit takes at most " +
                     std::to_string(limit::kMaxLimitPeriods) + " (shorten its duration)"
               : std::string("has [[fault]] tables; the limit is that of the nominal car")));
  }
}

/// The estimation of every run: the study's choice overrides each scenario's.
struct EstimationOutcome {
  bool observer = false;
  std::string note;  ///< for the progress line and the manifest
};

EstimationOutcome choose_estimation(const StudyConfig& config, const sim::Scenario& first) {
  if (config.estimation == EstimationChoice::true_state)
    return {false, "true state (estimation = \"true-state\" in the study file)"};
  const std::string why = observer_unavailable_reason(first);
  if (why.empty())
    return {true, first.observer == sim::ObserverKind::kalman
                      ? "time-varying Kalman filter of state and road (model at the damping applied "
                        "each period), from the noisy measurements"
                      : "extended H2 observer of state and road (LMI gain), from the noisy measurements"};
  if (config.estimation == EstimationChoice::observer)
    throw std::runtime_error("study: estimation = \"observer\" but the observer is not available: " + why);
  return {false, "true state: the observer is not available in this program (" + why + ")"};
}

/// Chains: all runs of one controller in order (a law whose solver need not be re-entrant holds a lock
/// anyway, and its chain then never waits on itself), the costliest chains first (periods times the law's
/// relative cost, from the catalogue) so that the workers finish together.
std::vector<std::vector<Task>> plan_chains(const StudyConfig& config,
                                           const std::vector<std::string>& controllers,
                                           const std::vector<sim::Scenario>& scenarios) {
  std::vector<std::vector<Task>> chains;
  std::map<std::string, double> cost;
  for (const std::string& c : controllers) {
    std::vector<Task> chain;
    double steps = 0.0;
    for (std::size_t i = 0; i < scenarios.size(); ++i) {
      const auto& ex = config.scenarios[i].exclude;
      if (std::find(ex.begin(), ex.end(), c) != ex.end()) continue;
      chain.push_back({i, c});
      steps += static_cast<double>(scenarios[i].steps());
    }
    cost[c] = steps * catalogue::find_controller(c)->relative_cost;
    if (!chain.empty()) chains.push_back(std::move(chain));
  }
  std::stable_sort(chains.begin(), chains.end(), [&](const auto& a, const auto& b) {
    return cost[a.front().controller] > cost[b.front().controller];
  });
  return chains;
}

/// What the runs leave for the manifest: one entry a run that succeeded (sorted by scenario and
/// controller), and the failures.
struct RunsOutcome {
  nlohmann::json runs = nlohmann::json::array();
  std::vector<std::string> errors;
};

/// Runs the chains, `config.jobs` at a time, each run's files under <out>/<scenario>/; counts the runs
/// done in `outcome`. A failed run is recorded and the others go on; stop_requested ends the chains
/// between runs.
RunsOutcome run_chains(const StudyConfig& config, const std::vector<std::vector<Task>>& chains,
                       const std::vector<sim::Scenario>& scenarios, const fs::path& out,
                       const std::function<void(const std::string&)>& say,
                       const std::function<bool()>& stop_requested, StudyOutcome& outcome) {
  std::mutex mutex;  // the progress lines and the results
  RunsOutcome result;
  sweep::parallel_for(static_cast<unsigned>(config.jobs), chains.size(), [&](std::size_t ci) {
    for (const Task& task : chains[ci]) {
      if (stop_requested()) return;  // the runs under way finish, no new one starts
      const sim::Scenario& scenario = scenarios[task.scenario];
      try {
        const run::RunRecord record = run::run_scenario(scenario, task.controller);
        const run::RunFiles files = run::save_run(scenario, task.controller, record, out / scenario.name);
        run::require_finite_results(record.metrics.to_json(), scenario.name + " / " + task.controller);
        std::lock_guard lock(mutex);
        ++outcome.runs_done;
        say(format("study: [%2zu/%zu] %-14s %-14s %6.2f s  (step time mean %.1f us, max %.0f us)",
                   outcome.runs_done, outcome.runs_total, scenario.name.c_str(), task.controller.c_str(),
                   record.wall_time_s, record.metrics.controller_time_mean_us,
                   record.metrics.controller_time_max_us));
        result.runs.push_back({{"scenario", scenario.name},
                               {"controller", task.controller},
                               {"csv", (fs::path(scenario.name) / files.csv.filename()).string()},
                               {"json", (fs::path(scenario.name) / files.json.filename()).string()},
                               {"wall_time_s", record.wall_time_s}});
      } catch (const std::exception& e) {
        std::lock_guard lock(mutex);
        ++outcome.runs_done;
        result.errors.push_back(scenario.name + " / " + task.controller + ": " + e.what());
        say("study: [" + std::to_string(outcome.runs_done) + "/" + std::to_string(outcome.runs_total) + "] " +
            scenario.name + " / " + task.controller + " FAILED: " + e.what());
      }
    }
  });
  std::sort(result.runs.begin(), result.runs.end(), [](const auto& a, const auto& b) {
    return std::tie(a["scenario"].template get_ref<const std::string&>(),
                    a["controller"].template get_ref<const std::string&>()) <
           std::tie(b["scenario"].template get_ref<const std::string&>(),
                    b["controller"].template get_ref<const std::string&>());
  });
  return result;
}

/// The manifest's `study` table: the study file's choices and how the runs went.
nlohmann::json study_table(const StudyConfig& config, const ControllerChoice& controllers,
                           const EstimationOutcome& estimation, const StudyOutcome& outcome,
                           double load_start) {
  return {{"name", config.name},
          {"description", config.description},
          {"config_file", config.file.string()},
          {"reference", config.reference},
          {"time_series", config.time_series},
          {"road_estimate_controller", config.road_estimate_controller},
          {"time_series_scenario", config.time_series_scenario},
          {"psd_scenario", config.psd_scenario},
          {"jobs", config.jobs},
          {"requested_controllers", config.controllers},
          {"controllers", controllers.run},
          {"skipped_controllers", controllers.skipped},
          {"estimation", estimation.observer ? "observer" : "true-state"},
          {"estimation_note", estimation.note},
          {"simulation_wall_time_s", outcome.simulation_wall_time_s},
          {"load_average_start", load_start},
          {"load_average_end", load_average()},
          {"cores", std::thread::hardware_concurrency()}};
}

/// The manifest's `scenarios` list: each as the study ran it, with the study's controllers it excludes.
nlohmann::json scenario_list(const StudyConfig& config, const StudyScenarios& loaded,
                             const std::vector<std::string>& controllers) {
  nlohmann::json list = nlohmann::json::array();
  for (std::size_t i = 0; i < loaded.scenarios.size(); ++i) {
    std::vector<std::string> excluded;
    for (const std::string& c : config.scenarios[i].exclude) {
      if (std::find(controllers.begin(), controllers.end(), c) != controllers.end()) excluded.push_back(c);
    }
    list.push_back(
        scenario_manifest_json(loaded.scenarios[i], config.scenarios[i], loaded.file_durations[i], excluded));
  }
  return list;
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

StudyOutcome run_study(const StudyConfig& config, const fs::path& out, const StudyHooks& hooks) {
  const auto say = [&](const std::string& line) {
    if (hooks.progress) hooks.progress(line);
  };
  const auto stop_requested = [&] { return hooks.stop_requested && hooks.stop_requested(); };
  const auto start = std::chrono::steady_clock::now();
  const double load_start = load_average();

  // Everything a bad file or key can fail is read and checked before any run: the controllers, the front
  // sweeps (their runs are set up, and checked, by run_sweep before any of them runs), the limit's table
  // and scenarios.
  const ControllerChoice controllers = choose_controllers(config, say);
  std::vector<sweep::SweepSpec> fronts;
  for (const fs::path& f : config.fronts) fronts.push_back(sweep::load_sweep_spec(f));
  check_limit(config);
  files::make_output_folder(out, "study");
  StudyScenarios loaded = load_scenarios(config);
  check_limit_scenarios(config, loaded.scenarios);

  const EstimationOutcome estimation = choose_estimation(config, loaded.scenarios.front());
  for (sim::Scenario& sc : loaded.scenarios)
    sc.estimation = estimation.observer ? sim::Estimation::observer : sim::Estimation::true_state;
  say("study: " + config.name + ", " + std::to_string(loaded.scenarios.size()) + " scenarios, " +
      std::to_string(controllers.run.size()) + " controllers, estimation: " + estimation.note);

  const std::vector<std::vector<Task>> chains = plan_chains(config, controllers.run, loaded.scenarios);
  StudyOutcome outcome;
  for (const auto& ch : chains) outcome.runs_total += ch.size();
  RunsOutcome runs = run_chains(config, chains, loaded.scenarios, out, say, stop_requested, outcome);
  outcome.simulation_wall_time_s = seconds_since(start);
  if (!runs.errors.empty()) {
    std::string all;
    for (const auto& e : runs.errors) all += "\n  " + e;
    throw std::runtime_error("study: " + std::to_string(runs.errors.size()) + " run(s) failed:" + all);
  }

  // The manifest: what the report needs beyond each run's JSON.
  nlohmann::json& manifest = outcome.manifest;
  manifest["study"] = study_table(config, controllers, estimation, outcome, load_start);
  manifest["vehicle"] = io::vehicle_to_json(loaded.scenarios.front().vehicle);
  manifest["scenarios"] = scenario_list(config, loaded, controllers.run);
  const std::size_t runs_done = runs.runs.size();
  manifest["runs"] = std::move(runs.runs);
  outcome.interrupted = stop_requested();
  if (outcome.interrupted) {
    manifest["interrupted"] = "stopped by the user (Ctrl-C) after " + std::to_string(runs_done) + " of " +
                              std::to_string(outcome.runs_total) +
                              " runs: the results are incomplete and there is no report";
  } else {
    manifest["fronts"] = run_fronts(config, fronts, out, hooks);
    outcome.interrupted = stop_requested();
    if (outcome.interrupted)
      manifest["interrupted"] = "stopped by the user (Ctrl-C) during the front sweeps: there is no report";
  }
  if (!outcome.interrupted && config.limit) {
    const auto limit_start = std::chrono::steady_clock::now();
    manifest["limit"] = {{"scenarios", run_limits(config, loaded.scenarios, out, hooks, stop_requested)}};
    manifest["limit"]["wall_time_s"] = seconds_since(limit_start);
    outcome.interrupted = stop_requested();
    if (outcome.interrupted)
      manifest["interrupted"] = "stopped by the user (Ctrl-C) during the limits: there is no report";
  }
  files::write_file_atomically(out / "study.json", manifest.dump(2));
  return outcome;
}

}  // namespace semiactive::study
