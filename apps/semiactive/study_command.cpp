/// `semiactive study`: runs a study file (data/study/study.toml by default; layout in
/// semiactive/study/study_config.hpp) with study::run_study, then python/study_report.py on its folder for
/// the figures and report.md / report.html, and prints the summary.
#include <chrono>
#include <csignal>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>

#include "argument_checks.hpp"
#include "child_process.hpp"
#include "commands.hpp"
#include "interrupt.hpp"
#include "python_support.hpp"
#include "semiactive/io/vehicle_file.hpp"
#include "semiactive/metrics/simulation_log.hpp"
#include "semiactive/study/study_runner.hpp"

namespace semiactive::apps {

namespace {

namespace fs = std::filesystem;

struct StudyOptions {
  std::string config;
  std::string out = "out/study";
  bool no_report = false;
};

void run_study_command(const StudyOptions& o) {
  // Ctrl-C from here on sets a flag: the runs under way finish, the rest are not started, the manifest says
  // so, and the command exits 130 without a report.
  const InterruptScope interrupt_scope;
  const auto start = std::chrono::steady_clock::now();
  const fs::path config_file =
      o.config.empty() ? io::data_directory() / "study" / "study.toml" : fs::path(o.config);
  const study::StudyConfig config = study::load_study_config(config_file);
  const fs::path out = o.out;
  if (out == fs::path("out/study")) files::make_output_folder("out", "--out (default out/study)");
  check_output_folder(out, "--out");

  // Fail before two minutes of simulation, not after.
  std::optional<std::string> python;
  const fs::path script = python_script("study_report.py");
  if (!o.no_report) {
    std::string tried;
    python = find_python(tried, "numpy, scipy, matplotlib");
    if (!python) {
      throw std::runtime_error(
          "study: the figures and the report need python3 with numpy, scipy and matplotlib, and none was "
          "found:" +
          tried +
          "\nOn Debian: apt-get install python3-numpy python3-scipy python3-matplotlib "
          "(scripts/install-deps.sh does it), or run with --no-report for the simulations only");
    }
    if (!fs::exists(script)) throw std::runtime_error("study: report script not found: " + script.string());
  }

  study::StudyHooks hooks;
  hooks.progress = [](const std::string& line) { std::cerr << line << '\n'; };
  hooks.stop_requested = [] { return interrupted(); };
  study::StudyOutcome outcome = study::run_study(config, out, hooks);
  const fs::path manifest_file = out / "study.json";
  if (outcome.interrupted) {
    throw CommandInterrupted("study: stopped by the user (Ctrl-C) after " +
                             std::to_string(outcome.runs_done) + " of " + std::to_string(outcome.runs_total) +
                             " runs; " + manifest_file.string() + " says so, no report was made");
  }
  std::cerr << "study: simulations done in " << outcome.simulation_wall_time_s << " s; wrote "
            << manifest_file.string() << '\n';

  if (o.no_report) {
    std::cout << "wrote the runs and " << manifest_file.string() << " (no report: --no-report)\n";
    return;
  }
  std::cerr << "study: figures and report (" << *python << " " << script.string() << ")\n";
  const ChildResult report = run_child({*python, script.string(), out.string()});
  if (!report.succeeded()) {
    if (interrupted() || (report.outcome == ChildResult::Outcome::signalled && report.code == SIGINT)) {
      outcome.manifest["interrupted"] =
          "stopped by the user (Ctrl-C) during the report: the runs are complete, "
          "the figures and report.html are not";
      files::write_file_atomically(manifest_file, outcome.manifest.dump(2));
      throw CommandInterrupted("study: stopped by the user (Ctrl-C) during the report; the runs and " +
                               manifest_file.string() + " are written, the report is not");
    }
    if (report.outcome == ChildResult::Outcome::not_started)
      throw std::runtime_error("study: the interpreter " + *python + " " + report.describe());
    throw std::runtime_error("study: the report script " + script.string() + " failed: it " +
                             report.describe());
  }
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
  study->callback([options] { run_study_command(*options); });
}

}  // namespace semiactive::apps
