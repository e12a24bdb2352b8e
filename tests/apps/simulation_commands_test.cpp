// `semiactive simulate` and `compare` run as a user would: every argument is checked before the first run
// and before anything is written; a bad name never leaves half the runs on disk.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "cli_runner.hpp"
#include "semiactive/io/vehicle_file.hpp"

namespace semiactive::apps {
namespace {

using semiactive::testing::run_cli;
using ::testing::HasSubstr;
using ::testing::Not;

std::filesystem::path fresh_folder(const std::string& name) {
  const std::filesystem::path folder = std::filesystem::temp_directory_path() / name;
  std::filesystem::remove_all(folder);
  return folder;
}

std::string scenario() {
  return (io::data_directory() / "scenarios" / "slides-bumps.toml").string();
}

TEST(CompareCommand, ChecksEveryControllerNameBeforeTheFirstRun) {
  const std::filesystem::path out = fresh_folder("semiactive_compare_names");
  struct Case {
    std::string controllers, expected;
  };
  const Case cases[] = {
      {"passive,skyhok", "--controllers: no controller named 'skyhok' (known: passive"},
      {"\",,,\"", "--controllers: an empty controller name"},
      {"passive,passive", "--controllers: 'passive' is given twice"},
  };
  for (const Case& c : cases) {
    const auto r = run_cli("compare --scenario " + scenario() + " --controllers " + c.controllers +
                           " --out " + out.string());
    EXPECT_NE(r.exit_code, 0) << r.output;
    EXPECT_THAT(r.output, HasSubstr(c.expected)) << r.output;
    EXPECT_THAT(r.output, Not(HasSubstr("%"))) << "a run started: " << r.output;
    EXPECT_FALSE(std::filesystem::exists(out)) << "wrote before checking: " << c.controllers;
  }
}

TEST(SimulateCommand, ChecksTheControllerAndTheOutputFolderBeforeRunning) {
  auto r = run_cli("simulate --scenario " + scenario() + " --controller lpv_mpc --out " +
                   fresh_folder("semiactive_simulate_name").string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.output, HasSubstr("--controller: no controller named 'lpv_mpc'")) << r.output;
  r = run_cli("simulate --scenario " + scenario() + " --out /dev/null");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.output, HasSubstr("--out: /dev/null exists and is not a directory")) << r.output;
  r = run_cli("simulate --scenario " + std::filesystem::temp_directory_path().string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.output, HasSubstr("not a regular file")) << r.output;
}

}  // namespace
}  // namespace semiactive::apps
