#include "run_support.hpp"

#include <iostream>

#include "argument_checks.hpp"
#include "semiactive/files/output_file.hpp"

namespace semiactive::apps {

std::filesystem::path output_folder(const std::string& given, const std::string& scenario_name) {
  if (given.empty()) {
    files::make_output_folder("out", "--out (default out/<scenario name>)");
    return std::filesystem::path("out") / scenario_name;
  }
  check_output_folder(given, "--out");
  return given;
}

RunOutput run_and_save(const sim::Scenario& scenario, const std::string& controller,
                       const std::filesystem::path& out, sim::RunOptions options) {
  options.progress = [&](double fraction) {
    std::cerr << "\r  " << scenario.name << " / " << controller << ": " << static_cast<int>(fraction * 100.0)
              << " %" << std::flush;
  };
  const run::RunRecord record = run::run_scenario(scenario, controller, options);
  std::cerr << "  (" << record.wall_time_s << " s)\n";
  const run::RunFiles files = run::save_run(scenario, controller, record, out);
  return {record.metrics, files.csv, files.json};
}

}  // namespace semiactive::apps
