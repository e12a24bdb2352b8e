// `semiactive study` stopped by Ctrl-C and with a failing report: the exit status and the manifest say what
// happened, and nothing claims success.
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "cli_runner.hpp"
#include "semiactive/io/vehicle_file.hpp"

extern char** environ;

namespace semiactive::apps {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

/// A study of the passive car on the slides' bumps, `scenarios` times `seconds` s each.
fs::path write_study(const std::string& name, int scenarios, double seconds) {
  const fs::path file = fs::temp_directory_path() / (name + ".toml");
  std::ofstream s(file);
  s << "[study]\nname = \"" << name
    << "\"\ncontrollers = [\"passive\"]\nestimation = \"true-state\"\njobs = 1\n"
    << "time_series = [\"passive\"]\nroad_estimate_controller = \"passive\"\n"
    << "time_series_scenario = \"slides-bumps\"\npsd_scenario = \"slides-bumps\"\n";
  for (int i = 0; i < scenarios; ++i) {
    s << "[[scenario]]\nfile = \"" << (io::data_directory() / "study" / "slides-bumps.toml").string()
      << "\"\nduration = " << seconds << "\nhandling = \"roll_rms\"\n";
  }
  return file;
}

nlohmann::json manifest(const fs::path& out) {
  std::ifstream in(out / "study.json");
  return nlohmann::json::parse(in);
}

TEST(StudyCommand, CtrlCStopsCleanlyWithExit130AndANoteInTheManifest) {
  const fs::path out = fs::temp_directory_path() / "semiactive_study_interrupted";
  fs::remove_all(out);
  const fs::path config = write_study("interrupted", 20, 10.0);
  const std::string cli = SEMIACTIVE_CLI, config_text = config.string(), out_text = out.string();
  std::vector<char*> argv = {const_cast<char*>(cli.c_str()),
                             const_cast<char*>("study"),
                             const_cast<char*>("--config"),
                             const_cast<char*>(config_text.c_str()),
                             const_cast<char*>("--out"),
                             const_cast<char*>(out_text.c_str()),
                             nullptr};
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ), 0);
  // Once the first run is written, press Ctrl-C.
  for (int i = 0; i < 600 && !fs::exists(out / "slides-bumps" / "passive.json"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_EQ(kill(pid, SIGINT), 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by the signal instead of stopping";
  EXPECT_EQ(WEXITSTATUS(status), 130);
  const nlohmann::json m = manifest(out);
  ASSERT_TRUE(m.contains("interrupted"));
  EXPECT_THAT(m["interrupted"].get<std::string>(), HasSubstr("stopped by the user"));
  EXPECT_LT(m["runs"].size(), 40u);
  EXPECT_FALSE(fs::exists(out / "report.html"));
  EXPECT_FALSE(fs::exists(out / "summary.md"));
}

TEST(StudyCommand, AFailingReportIsToldApartFromAMissingInterpreter) {
  const fs::path out = fs::temp_directory_path() / "semiactive_study_bad_report";
  fs::remove_all(out);
  // An "interpreter" that has numpy and matplotlib (the check passes) and whose report fails with status 3.
  const fs::path fake = fs::temp_directory_path() / "semiactive_fake_python.sh";
  std::ofstream(fake) << "#!/bin/sh\n[ \"$1\" = \"-c\" ] && exit 0\nexit 3\n";
  fs::permissions(fake, fs::perms::owner_all);
  setenv("SEMIACTIVE_PYTHON", fake.c_str(), 1);
  const auto failed = semiactive::testing::run_cli(
      "study --config " + write_study("bad_report", 1, 0.5).string() + " --out " + out.string());
  unsetenv("SEMIACTIVE_PYTHON");
  EXPECT_NE(failed.exit_code, 0);
  EXPECT_THAT(failed.output, HasSubstr("the report script"));
  EXPECT_THAT(failed.output, HasSubstr("failed: it exited with status 3")) << failed.output;
  EXPECT_THAT(failed.output, ::testing::Not(HasSubstr("none was found")));
}

}  // namespace
}  // namespace semiactive::apps
