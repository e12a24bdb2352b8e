/// `semiactive limit`: the clairvoyant optimum of the damping sequence of a scenario's run and its front.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>

#include "argument_checks.hpp"
#include "commands.hpp"
#include "run_support.hpp"
#include "semiactive/files/output_file.hpp"
#include "semiactive/limit/limit_files.hpp"
#include "semiactive/limit/scenario_limit.hpp"
#include "semiactive/run/run_files.hpp"

namespace semiactive::apps {

namespace {

struct LimitOptions {
  std::string scenario;
  std::string out;
  double tyre_load_weight = 0.0;
  int front = 0;
  bool match_passive = false;
  double duration = 0.0;
  std::string starts;  ///< comma-separated law names; empty: every real-time law
  int refined_starts = 1;
  int max_iterations = limit::LimitSettings{}.max_iterations;
  std::string comfort_weighting = "wk";
};

std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> names;
  std::size_t start = 0;
  while (!text.empty()) {
    const std::size_t comma = text.find(',', start);
    names.push_back(text.substr(start, comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return names;
}

void run_limit(const LimitOptions& o) {
  std::vector<sim::ScenarioOverride> overrides;
  if (o.duration != 0.0) {
    if (!(std::isfinite(o.duration) && o.duration > 0.0))
      throw std::invalid_argument("--duration: must be > 0 s");
    overrides.emplace_back("scenario.duration", toml::value<double>(o.duration));
  }
  limit::ScenarioLimitSettings settings;
  settings.start_laws = split(o.starts);
  if (!settings.start_laws.empty()) check_controller_names(settings.start_laws, "--starts");
  settings.refined_starts = o.refined_starts;
  settings.scp.max_iterations = o.max_iterations;
  settings.scp.tyre_load_weight = o.tyre_load_weight;
  settings.scp.comfort_weighting = limit::comfort_weighting_from(o.comfort_weighting, "--comfort-weighting");
  limit::check(settings.scp);
  const sim::Scenario scenario = sim::load_scenario(o.scenario, overrides);
  // The folder --out names is made (its parent must exist), as every command's output folder.
  const std::filesystem::path out = output_folder(o.out, scenario.name + "-limit");
  files::make_output_folder(out, "--out");
  const limit::ScenarioLimitProblem problem(scenario, settings,
                                            [](const std::string& line) { std::cerr << line << '\n'; });
  std::vector<limit::ScenarioLimit> front;
  limit::ScenarioLimit chosen;
  if (o.match_passive) {
    // The search's points are written as the front.
    chosen = problem.at_road_holding(problem.law_metrics().front().tyre_load_rms_ratio, front);
  } else if (o.front > 0) {
    front = limit::limit_front(problem, limit::front_weights(o.front));
    // The limit reported beside the front: the best comfort at a road holding no worse than passive's.
    chosen = limit::best_comfort_at_passive_road_holding(problem, front);
  } else {
    chosen = problem.solve(o.tyre_load_weight);
  }
  const limit::LimitFiles files = limit::save_limit(out, problem, chosen, front);
  const nlohmann::json j = limit::limit_to_json(problem, chosen);
  run::require_finite_results(j["metrics"], scenario.name + " / limit");
  const metrics::ClosedLoopMetrics& passive = problem.law_metrics().front();
  const limit::ComfortWeighting w = settings.scp.comfort_weighting;
  std::cout << "limit (tyre-load weight " << chosen.tyre_load_weight << "): " << limit::comfort_metric(w)
            << ' ' << limit::comfort_of(chosen.metrics, w) << " m/s^2 (passive "
            << limit::comfort_of(passive, w) << "), tyre load ratio " << chosen.metrics.tyre_load_rms_ratio
            << " (passive " << passive.tyre_load_rms_ratio << ")\n";
  if (!front.empty()) {
    const nlohmann::json f = limit::front_to_json(problem, front);
    std::cout << "at passive's road holding: " << f["at_passive_road_holding"].dump() << '\n';
  }
  std::cout << "wrote " << files.commands.string() << ", " << files.json.string();
  if (!front.empty()) std::cout << ", " << files.front_csv.string() << ", " << files.front_json.string();
  std::cout << '\n';
}

}  // namespace

void register_limit_command(CLI::App& app) {
  auto o = std::make_shared<LimitOptions>();
  CLI::App* cmd = app.add_subcommand(
      "limit", "The clairvoyant optimum of the damping sequence of a run (SCP with FMPC) and its front");
  cmd->add_option("--scenario", o->scenario, "Scenario file (TOML)")->required();
  cmd->add_option("--out", o->out, "Output folder (default out/<scenario name>-limit)");
  CLI::Option* weight = cmd->add_option("--tyre-load-weight", o->tyre_load_weight,
                                        "lambda: weight of the mean squared tyre-load ratio (default 0)");
  cmd->add_option("--front", o->front, "Sweep lambda over N points (0, then 0.1 .. 1000) and write the front")
      ->check(CLI::Range(2, 50))
      ->excludes(weight);
  cmd->add_flag("--match-passive", o->match_passive,
                "Search the weight whose limit holds the road as passive does (tyre_load_rms_ratio, 0.5 %)")
      ->excludes(weight)
      ->excludes("--front");
  cmd->add_option("--duration", o->duration, "Run length [s] (default: the scenario's)");
  cmd->add_option("--starts", o->starts,
                  "Comma-separated laws whose sequences are starts (default: every real-time law)");
  cmd->add_option("--refined-starts", o->refined_starts,
                  "Besides passive, how many of the best starts SCP refines")
      ->capture_default_str();
  cmd->add_option("--max-iterations", o->max_iterations, "SCP iterations per start")->capture_default_str();
  cmd->add_option("--comfort-weighting", o->comfort_weighting,
                  "The comfort term: wk (W_k RMS heave acceleration) or flat (RMS)")
      ->capture_default_str();
  cmd->callback([o] { run_limit(*o); });
}

}  // namespace semiactive::apps
