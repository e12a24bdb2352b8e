// `semiactive limit` and the replay of its sequence in `semiactive simulate`, run as a user would.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include <nlohmann/json.hpp>

#include "../support/fresh_folder.hpp"
#include "cli_runner.hpp"
#include "semiactive/io/vehicle_file.hpp"

namespace semiactive::apps {
namespace {

using semiactive::testing::run_cli;
using ::testing::HasSubstr;

nlohmann::json read_json(const std::filesystem::path& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

TEST(LimitCommand, WritesItsFilesAndSimulateReplaysItsSequenceToTheSameMetrics) {
  const std::filesystem::path out = semiactive::testing::fresh_folder("limit_cli");
  const std::string scenario = (io::data_directory() / "scenarios" / "iso-c-50kmh.toml").string();
  const auto limit = run_cli("limit --scenario " + scenario + " --duration 0.5 --starts skyhook --front 2 " +
                             "--max-iterations 5 --out " + (out / "limit").string());
  ASSERT_EQ(limit.exit_code, 0) << limit.output;
  EXPECT_THAT(limit.output, HasSubstr("SCP from passive"));
  for (const char* f : {"limit-commands.csv", "limit.json", "front.csv", "front.json"})
    EXPECT_TRUE(std::filesystem::exists(out / "limit" / f)) << f;
  const nlohmann::json front = read_json(out / "limit" / "front.json");
  EXPECT_EQ(front["points"].size(), 2u);
  EXPECT_EQ(front["laws"][0]["name"], "passive");
  const nlohmann::json l = read_json(out / "limit" / "limit.json");
  EXPECT_EQ(l["objective"]["comfort_weighting"], "wk");  // the default: the report's headline metric
  EXPECT_EQ(front["at_passive_road_holding"]["comfort_metric"], "heave_acceleration_wk_rms");
  // The sequence is 0.5 s long: the replay runs a copy of the scenario shortened the same way.
  std::ifstream in(scenario);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text.replace(text.find("duration = 60.0"), 15, "duration = 0.5");
  text.replace(text.find("../vehicles/sedan.toml"), 22,
               (io::data_directory() / "vehicles" / "sedan.toml").string());
  std::ofstream(out / "short.toml") << text;
  const auto again =
      run_cli("simulate --scenario " + (out / "short.toml").string() + " --controller replay --commands " +
              (out / "limit" / "limit-commands.csv").string() + " --out " + (out / "replay").string());
  ASSERT_EQ(again.exit_code, 0) << again.output;
  const nlohmann::json r = read_json(out / "replay" / "replay.json");
  EXPECT_EQ(r["metrics"]["heave_acceleration_rms"], l["metrics"]["heave_acceleration_rms"]);
  EXPECT_EQ(r["metrics"]["tyre_load_rms_ratio"], l["metrics"]["tyre_load_rms_ratio"]);
  EXPECT_EQ(r["metrics"]["fallback_steps"], 0);
}

TEST(LimitCommand, RefusesAWeightAndAFrontTogetherAndABadDuration) {
  const std::string scenario = (io::data_directory() / "scenarios" / "iso-c-50kmh.toml").string();
  const auto both = run_cli("limit --scenario " + scenario + " --tyre-load-weight 1 --front 3");
  EXPECT_NE(both.exit_code, 0);
  EXPECT_THAT(both.output, HasSubstr("excludes"));
  const auto duration = run_cli("limit --scenario " + scenario + " --duration -1");
  EXPECT_NE(duration.exit_code, 0);
  EXPECT_THAT(duration.output, HasSubstr("--duration: must be > 0 s"));
  const auto law = run_cli("limit --scenario " + scenario + " --starts nosuchlaw --duration 0.1");
  EXPECT_NE(law.exit_code, 0);
  EXPECT_THAT(law.output, HasSubstr("--starts: no controller named 'nosuchlaw'"));
  const auto weighting = run_cli("limit --scenario " + scenario + " --comfort-weighting iso --duration 0.1");
  EXPECT_NE(weighting.exit_code, 0);
  EXPECT_THAT(weighting.output, HasSubstr("--comfort-weighting: must be \"flat\" or \"wk\", got \"iso\""));
}

}  // namespace
}  // namespace semiactive::apps
