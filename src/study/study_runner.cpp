#include "semiactive/study/study_runner.hpp"

#include <algorithm>
#include <atomic>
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
#include "semiactive/run/shared_estimator_factory.hpp"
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

/// The observer when the program has it: asks the study's estimator factory for one (the factory keeps
/// the gain it designs, so the runs on that scenario reuse it). Empty when available, else why not.
std::string observer_unavailable_reason(const sim::Scenario& scenario, const sim::EstimatorFactory& factory) {
  sim::Scenario probe = scenario;
  probe.estimation = sim::Estimation::observer;
  try {
    const model::FullCarModel car(probe.vehicle);
    return factory(probe, car) ? "" : "the estimator factory returned no observer";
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
  for (const auto& c : catalogue::realtime_controller_catalogue()) realtime.insert(c.name);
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

}  // namespace

StudyOutcome run_study(const StudyConfig& config, const fs::path& out, const StudyHooks& hooks) {
  const auto say = [&](const std::string& line) {
    if (hooks.progress) hooks.progress(line);
  };
  const auto stop_requested = [&] { return hooks.stop_requested && hooks.stop_requested(); };
  const auto start = std::chrono::steady_clock::now();
  const double load_start = load_average();

  std::set<std::string> known;
  for (const auto& c : catalogue::controller_catalogue()) known.insert(c.name);
  std::vector<std::string> controllers, skipped;
  for (const std::string& c : config.controllers) (known.contains(c) ? controllers : skipped).push_back(c);
  for (const std::string& c : skipped)
    say("study: controller '" + c + "' is not in this program (see `semiactive list`): skipped");
  if (controllers.empty()) throw std::runtime_error("study: none of the requested controllers is available");

  // The front sweeps' files are read now: a bad key fails the study before it runs (their runs are set up,
  // and checked, by run_sweep before any of them runs).
  std::vector<sweep::SweepSpec> fronts;
  for (const fs::path& f : config.fronts) fronts.push_back(sweep::load_sweep_spec(f));
  check_limit(config);
  files::make_output_folder(out, "study");

  std::vector<sim::Scenario> scenarios;
  std::vector<double> file_durations;  // [s], the manifest's: before the study's own duration
  for (const StudyScenario& s : config.scenarios) {
    sim::Scenario sc = sim::load_scenario(s.file);
    file_durations.push_back(sc.duration_s);
    if (s.duration_s) sc.duration_s = *s.duration_s;
    scenarios.push_back(std::move(sc));
  }
  // What the limit refuses (a run too long for it, faults) fails the study before any run.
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

  // Estimation: the study's choice overrides each scenario's.
  const sim::EstimatorFactory factory = run::shared_estimator_factory();
  bool use_observer = false;
  std::string estimation_note;
  if (config.estimation == EstimationChoice::true_state) {
    estimation_note = "true state (estimation = \"true-state\" in the study file)";
  } else {
    const std::string why = observer_unavailable_reason(scenarios.front(), factory);
    if (why.empty()) {
      use_observer = true;
      estimation_note =
          scenarios.front().observer == sim::ObserverKind::kalman
              ? "time-varying Kalman filter of state and road (model at the damping applied "
                "each period), from the noisy measurements"
              : "extended H2 observer of state and road (LMI gain), from the noisy measurements";
    } else if (config.estimation == EstimationChoice::observer) {
      throw std::runtime_error("study: estimation = \"observer\" but the observer is not available: " + why);
    } else {
      estimation_note = "true state: the observer is not available in this program (" + why + ")";
    }
  }
  for (sim::Scenario& sc : scenarios)
    sc.estimation = use_observer ? sim::Estimation::observer : sim::Estimation::true_state;
  say("study: " + config.name + ", " + std::to_string(scenarios.size()) + " scenarios, " +
      std::to_string(controllers.size()) + " controllers, estimation: " + estimation_note);

  // Chains: all runs of one controller in order (IPOPT/MUMPS and the like need not be re-entrant),
  // the costliest chains first so that the workers finish together.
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
    const double weight = c.find("mpc") != std::string::npos ? (c == "optimal-mpc" ? 1000.0 : 20.0) : 1.0;
    cost[c] = steps * weight;
    if (!chain.empty()) chains.push_back(std::move(chain));
  }
  std::stable_sort(chains.begin(), chains.end(), [&](const auto& a, const auto& b) {
    return cost[a.front().controller] > cost[b.front().controller];
  });
  StudyOutcome outcome;
  for (const auto& ch : chains) outcome.runs_total += ch.size();

  std::mutex mutex;  // the progress lines and the results
  std::atomic<std::size_t> next_chain{0};
  std::vector<std::string> errors;
  nlohmann::json runs = nlohmann::json::array();
  auto worker = [&] {
    for (std::size_t ci = next_chain++; ci < chains.size(); ci = next_chain++) {
      for (const Task& task : chains[ci]) {
        if (stop_requested()) return;  // the runs under way finish, no new one starts
        const sim::Scenario& scenario = scenarios[task.scenario];
        const fs::path dir = out / scenario.name;
        try {
          sim::RunOptions options;
          options.estimator = factory;
          const run::RunRecord record = run::run_scenario(scenario, task.controller, options);
          const run::RunFiles files = run::save_run(scenario, task.controller, record, dir);
          run::require_finite_results(record.metrics.to_json(), scenario.name + " / " + task.controller);
          std::lock_guard lock(mutex);
          ++outcome.runs_done;
          say(format("study: [%2zu/%zu] %-14s %-14s %6.2f s  (step time mean %.1f us, max %.0f us)",
                     outcome.runs_done, outcome.runs_total, scenario.name.c_str(), task.controller.c_str(),
                     record.wall_time_s, record.metrics.controller_time_mean_us,
                     record.metrics.controller_time_max_us));
          runs.push_back({{"scenario", scenario.name},
                          {"controller", task.controller},
                          {"csv", (fs::path(scenario.name) / files.csv.filename()).string()},
                          {"json", (fs::path(scenario.name) / files.json.filename()).string()},
                          {"wall_time_s", record.wall_time_s}});
        } catch (const std::exception& e) {
          std::lock_guard lock(mutex);
          ++outcome.runs_done;
          errors.push_back(scenario.name + " / " + task.controller + ": " + e.what());
          say("study: [" + std::to_string(outcome.runs_done) + "/" + std::to_string(outcome.runs_total) +
              "] " + scenario.name + " / " + task.controller + " FAILED: " + e.what());
        }
      }
    }
  };
  {
    std::vector<std::jthread> workers;
    const int jobs = std::min<int>(config.jobs, static_cast<int>(chains.size()));
    for (int j = 0; j < jobs; ++j) workers.emplace_back(worker);
  }
  outcome.simulation_wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!errors.empty()) {
    std::string all;
    for (const auto& e : errors) all += "\n  " + e;
    throw std::runtime_error("study: " + std::to_string(errors.size()) + " run(s) failed:" + all);
  }

  // The manifest: what the report needs beyond each run's JSON.
  nlohmann::json& manifest = outcome.manifest;
  manifest["study"] = {{"name", config.name},
                       {"description", config.description},
                       {"config_file", config.file.string()},
                       {"reference", config.reference},
                       {"time_series", config.time_series},
                       {"road_estimate_controller", config.road_estimate_controller},
                       {"time_series_scenario", config.time_series_scenario},
                       {"psd_scenario", config.psd_scenario},
                       {"jobs", config.jobs},
                       {"requested_controllers", config.controllers},
                       {"controllers", controllers},
                       {"skipped_controllers", skipped},
                       {"estimation", use_observer ? "observer" : "true-state"},
                       {"estimation_note", estimation_note},
                       {"simulation_wall_time_s", outcome.simulation_wall_time_s},
                       {"load_average_start", load_start},
                       {"load_average_end", load_average()},
                       {"cores", std::thread::hardware_concurrency()}};
  manifest["vehicle"] = io::vehicle_to_json(scenarios.front().vehicle);
  nlohmann::json scenario_list = nlohmann::json::array();
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    std::vector<std::string> excluded;
    for (const std::string& c : config.scenarios[i].exclude) {
      if (std::find(controllers.begin(), controllers.end(), c) != controllers.end()) excluded.push_back(c);
    }
    scenario_list.push_back(
        scenario_manifest_json(scenarios[i], config.scenarios[i], file_durations[i], excluded));
  }
  manifest["scenarios"] = scenario_list;
  std::sort(runs.begin(), runs.end(), [](const auto& a, const auto& b) {
    return std::tie(a["scenario"].template get_ref<const std::string&>(),
                    a["controller"].template get_ref<const std::string&>()) <
           std::tie(b["scenario"].template get_ref<const std::string&>(),
                    b["controller"].template get_ref<const std::string&>());
  });
  manifest["runs"] = runs;
  outcome.interrupted = stop_requested();
  if (outcome.interrupted) {
    manifest["interrupted"] = "stopped by the user (Ctrl-C) after " + std::to_string(runs.size()) + " of " +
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
    manifest["limit"] = {{"scenarios", run_limits(config, scenarios, out, hooks, stop_requested)}};
    manifest["limit"]["wall_time_s"] =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - limit_start).count();
    outcome.interrupted = stop_requested();
    if (outcome.interrupted)
      manifest["interrupted"] = "stopped by the user (Ctrl-C) during the limits: there is no report";
  }
  files::write_file_atomically(out / "study.json", manifest.dump(2));
  return outcome;
}

}  // namespace semiactive::study
