/// `semiactive simulate`, `compare` and `list`: closed-loop runs of scenarios, their logs and metrics.
#include <algorithm>
#include <iostream>
#include <memory>
#include <sstream>

#include "argument_checks.hpp"
#include "commands.hpp"
#include "run_support.hpp"
#include "semiactive/catalogue/controller_factory.hpp"
#include "semiactive/io/vehicle_file.hpp"
#include "semiactive/metrics/comparison_table.hpp"
#include "semiactive/metrics/simulation_log.hpp"

namespace semiactive::apps {

namespace {

struct SimulateOptions {
  std::string scenario;
  std::string controller = "passive";
  std::string out;
  std::string commands;  ///< the replay law's command file
};

struct CompareOptions {
  std::string scenario;
  std::string controllers_text;  ///< comma-separated
  std::string out;
};

std::vector<std::string> split_names(const std::string& text) {
  std::vector<std::string> names;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    names.push_back(text.substr(start, comma - start));
    if (comma == std::string::npos) return names;
    start = comma + 1;
  }
}

void run_simulate(const SimulateOptions& o) {
  check_controller_names({o.controller}, "--controller");
  std::vector<sim::ScenarioOverride> overrides;
  if (!o.commands.empty()) {
    if (o.controller != "replay") throw std::invalid_argument("--commands: only for --controller replay");
    overrides.emplace_back("controllers.replay.file",
                           toml::value<std::string>(std::filesystem::absolute(o.commands).string()));
  }
  const sim::Scenario scenario = sim::load_scenario(o.scenario, overrides);
  const std::filesystem::path out = output_folder(o.out, scenario.name);
  const RunOutput run = run_and_save(scenario, o.controller, out);
  std::cout << "wrote " << run.csv.string() << " and " << run.json.string() << '\n';
  run::require_finite_results(run.metrics.to_json(), scenario.name + " / " + o.controller);
}

void run_compare(const CompareOptions& o) {
  // Every argument is checked before the first run: an unknown name must not surface after the
  // earlier runs were written.
  const std::vector<std::string> requested = split_names(o.controllers_text);
  check_controller_names(requested, "--controllers");
  const sim::Scenario scenario = sim::load_scenario(o.scenario);
  const std::filesystem::path out = output_folder(o.out, scenario.name);
  std::vector<std::string> names = requested;
  // The change against passive needs a passive run.
  if (std::find(names.begin(), names.end(), "passive") == names.end()) names.insert(names.begin(), "passive");
  metrics::NamedMetrics runs;
  nlohmann::json all = nlohmann::json::object();
  for (const std::string& name : names) {
    const RunOutput run = run_and_save(scenario, name, out);
    runs.emplace_back(name, run.metrics);
    all[name] = run.metrics.to_json();
  }
  const std::string table = metrics::markdown_table(runs);
  std::ostringstream md;
  md << "# " << scenario.name << "\n\n" << scenario.description << "\n\n" << table;
  files::write_file_atomically(out / "comparison.md", md.str());
  files::write_file_atomically(out / "comparison.json",
                               nlohmann::json{{"scenario", scenario.name}, {"metrics", all}}.dump(2));
  std::cout << "\n"
            << table << "\nwrote " << (out / "comparison.md").string() << ", "
            << (out / "comparison.json").string() << " and the CSV/JSON of each run in " << out.string()
            << '\n';
  run::require_finite_results(all, scenario.name);
}

void run_list() {
  const std::filesystem::path data = io::data_directory();
  std::cout << "Scenarios (" << (data / "scenarios").string() << "):\n";
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(data / "scenarios")) {
    if (entry.path().extension() == ".toml") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    try {
      const sim::Scenario s = sim::load_scenario(f);
      std::cout << "  " << f.filename().string() << "  " << s.description << '\n';
    } catch (const std::exception& e) {
      std::cout << "  " << f.filename().string() << "  (invalid: " << e.what() << ")\n";
    }
  }
  std::cout << "Vehicles (" << (data / "vehicles").string() << "):\n";
  files.clear();
  for (const auto& entry : std::filesystem::directory_iterator(data / "vehicles")) {
    if (entry.path().extension() == ".toml") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  for (const auto& f : files) std::cout << "  " << f.filename().string() << '\n';
  std::cout << "Controllers:\n";
  for (const auto& c : catalogue::controller_catalogue()) {
    std::cout << "  " << c.name << std::string(std::max<std::size_t>(2, 24 - c.name.size()), ' ')
              << c.description << '\n';
  }
}

}  // namespace

void register_simulation_commands(CLI::App& app) {
  auto sim_options = std::make_shared<SimulateOptions>();
  CLI::App* simulate =
      app.add_subcommand("simulate", "Run one controller on a scenario; write the CSV log and JSON metrics");
  simulate->add_option("--scenario", sim_options->scenario, "Scenario file (TOML)")->required();
  simulate->add_option("--controller", sim_options->controller, "Controller name (see `semiactive list`)")
      ->capture_default_str();
  simulate->add_option("--out", sim_options->out, "Output folder (default out/<scenario name>)");
  simulate->add_option("--commands", sim_options->commands,
                       "Command file of the replay law (CSV; sets [controllers.replay] file)");
  simulate->callback([sim_options] { run_simulate(*sim_options); });

  auto cmp_options = std::make_shared<CompareOptions>();
  CLI::App* compare =
      app.add_subcommand("compare", "Run several controllers on a scenario; print the metrics table");
  compare->add_option("--scenario", cmp_options->scenario, "Scenario file (TOML)")->required();
  // One argument, split here: a list option would take "--controllers ,,," and the options after it.
  compare->add_option("--controllers", cmp_options->controllers_text, "Comma-separated controller names")
      ->required();
  compare->add_option("--out", cmp_options->out, "Output folder (default out/<scenario name>)");
  compare->callback([cmp_options] { run_compare(*cmp_options); });

  app.add_subcommand("list", "List the shipped scenarios, vehicles and controllers")->callback(run_list);
}

}  // namespace semiactive::apps
