/// `semiactive study`: the reference study of issue 7. Runs every scenario of a study file
/// (data/study/study.toml) with every requested controller that this program knows, two runs at a time,
/// writes the CSV log and JSON metrics of each run and a manifest (study.json) under one folder, then
/// runs python/study_report.py for the figures and report.md / report.html and prints the summary.
///
/// Study file layout (every key but `controllers` and `[[scenario]].file` optional):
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
///   [[scenario]]
///   file                         scenario TOML, relative to the study file
///   duration                     [s], overrides the file's (to keep the study short)
///   exclude = [...]              controllers not run on this scenario (with `exclude_reason`)
///   handling = "roll_rms"        the handling index of the comfort/handling chart (a metrics key)
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <variant>

#include "commands.hpp"
#include "python_support.hpp"
#include "run_support.hpp"
#include "semiactive/control/controller_factory.hpp"
#include "semiactive/io/toml_table.hpp"
#include "semiactive/io/vehicle_file.hpp"
#include "semiactive/sim/simulation_log.hpp"
#include "semiactive/sweep/sweep.hpp"
#include "semiactive/sweep/sweep_executor.hpp"
#include "semiactive/sweep/sweep_spec.hpp"

namespace semiactive::apps {

namespace {

namespace fs = std::filesystem;

enum class EstimationChoice { automatic, observer, true_state };

struct StudyScenario {
  fs::path file;
  std::optional<double> duration_s;
  std::vector<std::string> exclude;
  std::string exclude_reason;
  std::string handling = "roll_rms";
};

struct StudyConfig {
  fs::path file;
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
  std::vector<fs::path> fronts;
  std::vector<StudyScenario> scenarios;
};

struct StudyOptions {
  std::string config;
  std::string out = "out/study";
  bool no_report = false;
};

// --- Strict reading of the study file (string arrays are not in io::TomlTable) -------------------

class StrictTable {
 public:
  StrictTable(const toml::table& t, std::string file, std::string path)
      : t_(t), file_(std::move(file)), path_(std::move(path)) {}

  [[noreturn]] void fail(std::string_view key, std::string_view reason) const {
    throw std::invalid_argument(file_ + ": " + (path_.empty() ? "" : path_ + ".") + std::string(key) + ": " +
                                std::string(reason));
  }
  bool has(std::string_view key) const { return t_.contains(key); }
  const toml::node* get(std::string_view key) {
    read_.insert(std::string(key));
    return t_.get(key);
  }
  std::optional<std::string> string(std::string_view key) {
    const toml::node* n = get(key);
    if (n == nullptr) return std::nullopt;
    if (!n->is_string()) fail(key, "must be a string");
    return n->value<std::string>();
  }
  std::optional<double> number(std::string_view key) {
    const toml::node* n = get(key);
    if (n == nullptr) return std::nullopt;
    if (!n->is_number()) fail(key, "must be a number");
    return n->value<double>();
  }
  std::optional<std::vector<std::string>> strings(std::string_view key) {
    const toml::node* n = get(key);
    if (n == nullptr) return std::nullopt;
    const toml::array* a = n->as_array();
    if (a == nullptr) fail(key, "must be an array of strings");
    std::vector<std::string> out;
    for (const toml::node& e : *a) {
      if (!e.is_string()) fail(key, "must be an array of strings");
      out.push_back(*e.value<std::string>());
    }
    return out;
  }
  void finish() const {
    for (const auto& [key, node] : t_) {
      if (!read_.contains(std::string(key.str()))) fail(key.str(), "unknown key");
    }
  }

 private:
  const toml::table& t_;
  std::string file_, path_;
  std::set<std::string> read_;
};

StudyConfig load_study_config(const fs::path& file) {
  const toml::table doc = io::parse_toml_file(file);
  StudyConfig c;
  c.file = file;
  StrictTable root(doc, file.string(), "");
  const toml::node* study_node = root.get("study");
  if (study_node == nullptr || !study_node->is_table()) root.fail("study", "missing table");
  StrictTable study(*study_node->as_table(), file.string(), "study");
  c.name = study.string("name").value_or(c.name);
  c.description = study.string("description").value_or("");
  const auto controllers = study.strings("controllers");
  if (!controllers || controllers->empty()) study.fail("controllers", "must list at least one controller");
  c.controllers = *controllers;
  const std::string estimation = study.string("estimation").value_or("auto");
  if (estimation == "auto") {
    c.estimation = EstimationChoice::automatic;
  } else if (estimation == "observer") {
    c.estimation = EstimationChoice::observer;
  } else if (estimation == "true-state") {
    c.estimation = EstimationChoice::true_state;
  } else {
    study.fail("estimation", "must be \"auto\", \"observer\" or \"true-state\", got \"" + estimation + "\"");
  }
  const double jobs = study.number("jobs").value_or(2.0);
  if (jobs < 1.0 || jobs > 64.0 || jobs != static_cast<int>(jobs))
    study.fail("jobs", "must be an integer in [1, 64]");
  c.jobs = static_cast<int>(jobs);
  c.reference = study.string("reference").value_or(c.reference);
  c.time_series = study.strings("time_series").value_or(c.time_series);
  c.road_estimate_controller = study.string("road_estimate_controller").value_or(c.road_estimate_controller);
  c.time_series_scenario = study.string("time_series_scenario").value_or("");
  c.psd_scenario = study.string("psd_scenario").value_or("");
  for (const std::string& f : study.strings("fronts").value_or(std::vector<std::string>{}))
    c.fronts.push_back(fs::path(f).is_relative() ? file.parent_path() / f : fs::path(f));
  study.finish();

  const toml::node* scenarios = root.get("scenario");
  if (scenarios == nullptr || !scenarios->is_array_of_tables())
    root.fail("scenario", "missing [[scenario]] tables");
  int i = 0;
  for (const toml::node& n : *scenarios->as_array()) {
    StrictTable t(*n.as_table(), file.string(), "scenario[" + std::to_string(i++) + "]");
    StudyScenario s;
    const auto f = t.string("file");
    if (!f) t.fail("file", "missing (the scenario TOML, relative to the study file)");
    s.file = fs::path(*f).is_relative() ? file.parent_path() / *f : fs::path(*f);
    s.duration_s = t.number("duration");
    if (s.duration_s && !(*s.duration_s > 0.0)) t.fail("duration", "must be > 0");
    s.exclude = t.strings("exclude").value_or(std::vector<std::string>{});
    s.exclude_reason = t.string("exclude_reason").value_or("");
    s.handling = t.string("handling").value_or(s.handling);
    if (s.handling != "roll_rms" && s.handling != "tyre_load_rms_ratio" && s.handling != "pitch_rms") {
      t.fail("handling", "must be \"roll_rms\", \"pitch_rms\" or \"tyre_load_rms_ratio\"");
    }
    t.finish();
    c.scenarios.push_back(std::move(s));
  }
  root.finish();
  return c;
}

// --- Python ---------------------------------------------------------------------------------------

fs::path report_script() {
  return python_script("study_report.py");
}

/// The 1-minute load average of the machine (from /proc/loadavg; -1 when unknown): the step times are
/// wall-clock times, inflated when other work competes for the cores.
double load_average() {
  std::ifstream f("/proc/loadavg");
  double load = -1.0;
  if (!(f >> load)) return -1.0;
  return load;
}

// --- Runs -----------------------------------------------------------------------------------------

struct Task {
  std::size_t scenario;
  std::string controller;
};

nlohmann::json vehicle_json(const model::VehicleParameters& v) {
  auto axle = [](const model::AxleParameters& a) {
    return nlohmann::json{{"unsprung_mass", a.unsprung_mass},
                          {"spring_stiffness", a.spring_stiffness},
                          {"nominal_damping", a.nominal_damping},
                          {"tyre_stiffness", a.tyre_stiffness}};
  };
  return {{"name", v.name},
          {"source", v.source},
          {"sprung_mass", v.sprung_mass},
          {"roll_inertia", v.roll_inertia},
          {"pitch_inertia", v.pitch_inertia},
          {"lf", v.lf},
          {"lr", v.lr},
          {"tf", v.tf},
          {"tr", v.tr},
          {"front", axle(v.front)},
          {"rear", axle(v.rear)},
          {"c_min", v.damper.c_min},
          {"c_max", v.damper.c_max},
          {"time_constant", v.damper.time_constant},
          {"travel_limit", v.damper.travel_limit}};
}

nlohmann::json road_json(const std::vector<road::RoadSegment>& road) {
  nlohmann::json out = nlohmann::json::array();
  for (const road::RoadSegment& seg : road) {
    if (const auto* b = std::get_if<road::BumpSegment>(&seg)) {
      const char* tracks = b->tracks == road::TrackSelection::both   ? "both"
                           : b->tracks == road::TrackSelection::left ? "left"
                                                                     : "right";
      out.push_back({{"type", "bump"},
                     {"start_m", b->start_m},
                     {"length_m", b->length_m},
                     {"height_m", b->height_m},
                     {"tracks", tracks}});
    } else if (const auto* s = std::get_if<road::IsoSegment>(&seg)) {
      out.push_back({{"type", "iso"}, {"start_m", s->start_m}, {"length_m", s->length_m}, {"seed", s->seed}});
    } else {
      out.push_back({{"type", "csv"}});
    }
  }
  return out;
}

/// The observer when the program has it: asks the study's estimator factory for one (the factory
/// keeps the gain it designs, so the runs on that scenario reuse it).
std::pair<bool, std::string> observer_available(const sim::Scenario& scenario,
                                                const sim::EstimatorFactory& factory) {
  sim::Scenario probe = scenario;
  probe.estimation = sim::Estimation::observer;
  try {
    const model::FullCarModel car(probe.vehicle);
    auto estimator = factory(probe, car);
    return {estimator != nullptr, estimator ? "" : "the estimator factory returned no observer"};
  } catch (const std::exception& e) {
    return {false, e.what()};
  }
}

/// Runs the study's front sweeps (already loaded and checked) into <out>/fronts/<name>; their folders for
/// the manifest. A sweep that was already complete in that folder is resumed, so nothing is rerun.
nlohmann::json run_fronts(const StudyConfig& config, const std::vector<sweep::SweepSpec>& fronts,
                          const fs::path& out) {
  nlohmann::json list = nlohmann::json::array();
  for (std::size_t i = 0; i < fronts.size(); ++i) {
    const sweep::SweepSpec& spec = fronts[i];
    const fs::path dir = out / "fronts" / spec.name;
    fs::remove_all(dir);
    sweep::ThreadPoolExecutor executor(static_cast<unsigned>(config.jobs));
    sweep::SweepOptions options;
    options.progress = [&](const sweep::SweepProgress& p) {
      if (p.done == p.total || p.done % 10 == 0)
        std::fprintf(stderr, "study: fronts %s: %zu / %zu runs\n", spec.name.c_str(), p.done, p.total);
    };
    const sweep::SweepSummary summary = sweep::run_sweep(spec, dir, executor, options);
    std::fprintf(stderr, "study: fronts %s: %zu runs in %.1f s (%zu failed)\n", spec.name.c_str(),
                 summary.done, summary.wall_time_s, summary.failed);
    list.push_back({{"name", spec.name},
                    {"file", config.fronts[i].string()},
                    {"dir", (fs::path("fronts") / spec.name).string()},
                    {"runs", summary.runs},
                    {"failed", summary.failed}});
  }
  return list;
}

void run_study(const StudyOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  const double load_start = load_average();
  const fs::path config_file =
      o.config.empty() ? io::data_directory() / "study" / "study.toml" : fs::path(o.config);
  const StudyConfig config = load_study_config(config_file);
  const fs::path out = o.out;

  // Fail before two minutes of simulation, not after.
  std::optional<std::string> python;
  const fs::path script = report_script();
  if (!o.no_report) {
    python = find_python();
    if (!python) {
      throw std::runtime_error(
          "study: the figures and the report need python3 with numpy and matplotlib, and none was found "
          "(tried $SEMIACTIVE_PYTHON, python3, /usr/bin/python3). On Debian: apt-get install python3-numpy "
          "python3-matplotlib (scripts/install-deps.sh does it), or run with --no-report for the simulations "
          "only");
    }
    if (!fs::exists(script)) throw std::runtime_error("study: report script not found: " + script.string());
  }

  std::set<std::string> known;
  for (const auto& c : control::controller_catalogue()) known.insert(c.name);
  std::vector<std::string> controllers, skipped;
  for (const std::string& c : config.controllers) (known.contains(c) ? controllers : skipped).push_back(c);
  for (const std::string& c : skipped) {
    std::cerr << "study: controller '" << c << "' is not in this program (see `semiactive list`): skipped\n";
  }
  if (controllers.empty()) throw std::runtime_error("study: none of the requested controllers is available");

  // The front sweeps' files are read now: a bad key fails the study before it runs (their runs are set up,
  // and checked, by run_sweep before any of them runs).
  std::vector<sweep::SweepSpec> fronts;
  for (const fs::path& f : config.fronts) fronts.push_back(sweep::load_sweep_spec(f));

  std::vector<sim::Scenario> scenarios;
  for (const StudyScenario& s : config.scenarios) {
    sim::Scenario sc = sim::load_scenario(s.file);
    if (s.duration_s) sc.duration_s = *s.duration_s;
    scenarios.push_back(std::move(sc));
  }

  // Estimation: the study's choice overrides each scenario's.
  const sim::EstimatorFactory factory = estimator_factory();
  bool use_observer = false;
  std::string estimation_note;
  if (config.estimation == EstimationChoice::true_state) {
    estimation_note = "true state (estimation = \"true-state\" in the study file)";
  } else {
    const auto [available, why] = observer_available(scenarios.front(), factory);
    if (available) {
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
  for (sim::Scenario& sc : scenarios) {
    sc.estimation = use_observer ? sim::Estimation::observer : sim::Estimation::true_state;
  }
  std::cerr << "study: " << config.name << ", " << scenarios.size() << " scenarios, " << controllers.size()
            << " controllers, estimation: " << estimation_note << '\n';

  // Chains: all runs of one controller in order (IPOPT/MUMPS and the like need not be re-entrant),
  // the costliest chains first so that the two workers finish together.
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
  std::size_t total = 0;
  for (const auto& ch : chains) total += ch.size();

  std::mutex mutex;          // stderr and the results
  std::mutex factory_mutex;  // the estimator factory: its gain cache, and an observer design may use CSDP
  std::atomic<std::size_t> next_chain{0};
  std::size_t done = 0;
  std::vector<std::string> errors;
  nlohmann::json runs = nlohmann::json::array();
  auto worker = [&] {
    for (std::size_t ci = next_chain++; ci < chains.size(); ci = next_chain++) {
      for (const Task& task : chains[ci]) {
        const sim::Scenario& scenario = scenarios[task.scenario];
        const fs::path dir = out / scenario.name;
        try {
          sim::RunOptions options;
          options.estimator = [&](const sim::Scenario& s, const model::FullCarModel& car) {
            std::lock_guard lock(factory_mutex);
            return factory(s, car);
          };
          const auto t0 = std::chrono::steady_clock::now();
          const sim::ClosedLoopLog log = sim::run_closed_loop(scenario, task.controller, options);
          const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          const metrics::ClosedLoopMetrics m = metrics::closed_loop_metrics(log, scenario.vehicle);
          write_log(scenario, log, dir / (task.controller + ".csv"));
          const nlohmann::json summary = {{"configuration", scenario_json(scenario, task.controller)},
                                          {"metrics", m.to_json()},
                                          {"wall_time_s", seconds}};
          sim::write_file_atomically(dir / (task.controller + ".json"), summary.dump(2));
          std::lock_guard lock(mutex);
          ++done;
          std::fprintf(stderr,
                       "study: [%2zu/%zu] %-14s %-14s %6.2f s  (step time mean %.1f us, max %.0f us)\n", done,
                       total, scenario.name.c_str(), task.controller.c_str(), seconds,
                       m.controller_time_mean_us, m.controller_time_max_us);
          runs.push_back({{"scenario", scenario.name},
                          {"controller", task.controller},
                          {"csv", (fs::path(scenario.name) / (task.controller + ".csv")).string()},
                          {"json", (fs::path(scenario.name) / (task.controller + ".json")).string()},
                          {"wall_time_s", seconds}});
        } catch (const std::exception& e) {
          std::lock_guard lock(mutex);
          ++done;
          errors.push_back(scenario.name + " / " + task.controller + ": " + e.what());
          std::cerr << "study: [" << done << "/" << total << "] " << scenario.name << " / " << task.controller
                    << " FAILED: " << e.what() << '\n';
        }
      }
    }
  };
  {
    std::vector<std::jthread> workers;
    const int jobs = std::min<int>(config.jobs, static_cast<int>(chains.size()));
    for (int j = 0; j < jobs; ++j) workers.emplace_back(worker);
  }
  const double sim_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!errors.empty()) {
    std::string all;
    for (const auto& e : errors) all += "\n  " + e;
    throw std::runtime_error("study: " + std::to_string(errors.size()) + " run(s) failed:" + all);
  }

  // The manifest: what the report needs beyond each run's JSON.
  nlohmann::json manifest;
  manifest["study"] = {{"name", config.name},
                       {"description", config.description},
                       {"config_file", config_file.string()},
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
                       {"simulation_wall_time_s", sim_seconds},
                       {"load_average_start", load_start},
                       {"load_average_end", load_average()},
                       {"cores", std::thread::hardware_concurrency()}};
  manifest["vehicle"] = vehicle_json(scenarios.front().vehicle);
  nlohmann::json sc = nlohmann::json::array();
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    const sim::Scenario& s = scenarios[i];
    const StudyScenario& st = config.scenarios[i];
    double file_duration = s.duration_s;
    if (st.duration_s) file_duration = sim::load_scenario(st.file).duration_s;
    std::vector<std::string> excluded;
    for (const std::string& c : st.exclude) {
      if (known.contains(c) && std::find(controllers.begin(), controllers.end(), c) != controllers.end()) {
        excluded.push_back(c);
      }
    }
    sc.push_back({{"name", s.name},
                  {"description", s.description},
                  {"file", st.file.string()},
                  {"speed_kmh", s.speed_mps * 3.6},
                  {"duration_s", s.duration_s},
                  {"file_duration_s", file_duration},
                  {"damper", s.damper == sim::DamperKind::ideal ? "ideal" : "er"},
                  {"er_damper",
                   {{"c0", s.er_damper.c0},
                    {"k0", s.er_damper.k0},
                    {"fc", s.er_damper.fc},
                    {"c1", s.er_damper.c1},
                    {"k1", s.er_damper.k1},
                    {"reference_rate", s.er_damper.reference_rate}}},
                  {"acceleration_noise", s.sensors.acceleration_noise},
                  {"position_noise", s.sensors.position_noise},
                  {"measurements", std::string(model::to_string(s.sensors.set))},
                  {"ts", s.ts},
                  {"plant_step", s.plant.step},
                  {"road", road_json(s.road)},
                  {"handling", st.handling},
                  {"excluded", excluded},
                  {"exclude_reason", st.exclude_reason}});
  }
  manifest["scenarios"] = sc;
  std::sort(runs.begin(), runs.end(), [](const auto& a, const auto& b) {
    return std::tie(a["scenario"].template get_ref<const std::string&>(),
                    a["controller"].template get_ref<const std::string&>()) <
           std::tie(b["scenario"].template get_ref<const std::string&>(),
                    b["controller"].template get_ref<const std::string&>());
  });
  manifest["runs"] = runs;
  manifest["fronts"] = run_fronts(config, fronts, out);
  sim::write_file_atomically(out / "study.json", manifest.dump(2));
  std::cerr << "study: simulations done in " << sim_seconds << " s; wrote " << (out / "study.json").string()
            << '\n';

  if (o.no_report) {
    std::cout << "wrote the runs and " << (out / "study.json").string() << " (no report: --no-report)\n";
    return;
  }
  std::cerr << "study: figures and report (" << *python << " " << script.string() << ")\n";
  const std::string cmd =
      shell_quote(*python) + " " + shell_quote(script.string()) + " " + shell_quote(out.string());
  if (std::system(cmd.c_str()) != 0) throw std::runtime_error("study: the report script failed: " + cmd);
  std::ifstream summary(out / "summary.md");
  if (!summary)
    throw std::runtime_error("study: the report script wrote no " + (out / "summary.md").string());
  std::cout << summary.rdbuf() << '\n';
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << "report: " << fs::absolute(out / "report.html").string() << "  (study took " << std::fixed
            << std::setprecision(1) << seconds << " s)\n";
}

}  // namespace

void register_study_command(CLI::App& app) {
  auto options = std::make_shared<StudyOptions>();
  CLI::App* study = app.add_subcommand(
      "study", "Run the reference study (scenarios x controllers), make its figures and report.html");
  study->add_option("--config", options->config, "Study file (TOML; default data/study/study.toml)");
  study->add_option("--out", options->out, "Output folder")->capture_default_str();
  study->add_flag("--no-report", options->no_report, "Only the simulations (no Python needed)");
  study->callback([options] { run_study(*options); });
}

}  // namespace semiactive::apps
