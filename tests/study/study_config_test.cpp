#include "semiactive/study/study_config.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "study_files.hpp"

namespace semiactive::study {
namespace {

using ::testing::HasSubstr;

std::string error_of(const std::string& text) {
  const auto dir = testing::fresh_folder("study_config_error");
  try {
    (void)load_study_config(testing::write_study(dir, text));
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(StudyConfig, ReadsEveryKeyAndResolvesFilesAgainstTheStudyFile) {
  const auto dir = testing::fresh_folder("study_config_read");
  const StudyConfig c = load_study_config(testing::write_study(dir, R"(
[study]
name = "mine"
controllers = ["passive", "skyhook"]
estimation = "true-state"
jobs = 3
time_series = ["skyhook"]
fronts = ["fronts.toml"]
[[scenario]]
file = "bumps.toml"
duration = 1.5
exclude = ["skyhook"]
exclude_reason = "not needed"
handling = "pitch_rms"
)"));
  EXPECT_EQ(c.name, "mine");
  EXPECT_EQ(c.controllers, (std::vector<std::string>{"passive", "skyhook"}));
  EXPECT_EQ(c.estimation, EstimationChoice::true_state);
  EXPECT_EQ(c.jobs, 3);
  EXPECT_EQ(c.time_series, std::vector<std::string>{"skyhook"});
  EXPECT_EQ(c.reference, "passive");  // a default
  ASSERT_EQ(c.fronts.size(), 1u);
  EXPECT_EQ(c.fronts[0], dir / "fronts.toml");
  ASSERT_EQ(c.scenarios.size(), 1u);
  EXPECT_EQ(c.scenarios[0].file, dir / "bumps.toml");
  EXPECT_EQ(c.scenarios[0].duration_s, 1.5);
  EXPECT_EQ(c.scenarios[0].exclude, std::vector<std::string>{"skyhook"});
  EXPECT_EQ(c.scenarios[0].handling, "pitch_rms");
}

TEST(StudyConfig, ReadsTheLimitTableAndHasNoLimitWithoutIt) {
  const std::string head = "[study]\ncontrollers = [\"passive\"]\n[[scenario]]\nfile = \"a.toml\"\n";
  const auto dir = testing::fresh_folder("study_config_limit");
  EXPECT_FALSE(load_study_config(testing::write_study(dir, head)).limit.has_value());
  const StudyConfig c = load_study_config(testing::write_study(
      dir, head + "[limit]\npoints = 4\nmax_iterations = 7\nstarts = [\"skyhook\"]\nrefined_starts = 0\n"
                  "comfort_weighting = \"flat\"\n"));
  ASSERT_TRUE(c.limit.has_value());
  EXPECT_EQ(c.limit->points, 4);
  EXPECT_EQ(c.limit->max_iterations, 7);
  EXPECT_EQ(c.limit->starts, std::vector<std::string>{"skyhook"});
  EXPECT_EQ(c.limit->refined_starts, 0);
  EXPECT_EQ(c.limit->comfort_weighting, "flat");
  const StudyConfig d = load_study_config(testing::write_study(dir, head + "[limit]\n"));
  ASSERT_TRUE(d.limit.has_value());
  EXPECT_EQ(d.limit->points, 3);  // the defaults
  EXPECT_TRUE(d.limit->starts.empty());
  EXPECT_EQ(d.limit->comfort_weighting, "wk");  // the report's headline metric
  EXPECT_THAT(error_of(head + "[limit]\ncomfort_weighting = \"iso\"\n"),
              HasSubstr("study.toml: limit.comfort_weighting: must be \"wk\" or \"flat\", got \"iso\""));
  EXPECT_THAT(error_of(head + "[limit]\npoints = 1\n"),
              HasSubstr("study.toml: limit.points: must be an integer in [2, 50]"));
  EXPECT_THAT(error_of(head + "[limit]\nmax_iterations = 0.5\n"),
              HasSubstr("limit.max_iterations: must be an integer"));
  EXPECT_THAT(error_of(head + "[limit]\nfront = 3\n"), HasSubstr("limit.front: unknown key"));
}

TEST(StudyConfig, ErrorsNameTheFileTheKeyAndTheReason) {
  const std::string scenario = "\n[[scenario]]\nfile = \"a.toml\"\n";
  EXPECT_THAT(error_of("[study]\ncontrollers = [\"passive\"]\ncolour = 1\n" + scenario),
              HasSubstr("study.toml: study.colour: unknown key"));
  EXPECT_THAT(error_of("[study]\ncontrollers = []\n" + scenario),
              HasSubstr("study.controllers: must list at least one controller"));
  EXPECT_THAT(error_of("[study]\ncontrollers = [\"passive\", 3]\n" + scenario),
              HasSubstr("study.controllers: element 1 must be a string, got an integer"));
  EXPECT_THAT(error_of("[study]\ncontrollers = [\"passive\"]\njobs = 2.5\n" + scenario),
              HasSubstr("study.jobs: must be an integer in [1, 64]"));
  EXPECT_THAT(error_of("[study]\ncontrollers = [\"passive\"]\nestimation = \"magic\"\n" + scenario),
              HasSubstr("study.estimation: must be \"auto\", \"observer\" or \"true-state\""));
  EXPECT_THAT(error_of("[study]\ncontrollers = [\"passive\"]\n"),
              HasSubstr("scenario: missing [[scenario]]"));
  EXPECT_THAT(error_of("[study]\ncontrollers = [\"passive\"]\n[[scenario]]\nduration = 1.0\n"),
              HasSubstr("scenario[0].file: missing"));
  EXPECT_THAT(error_of("[study]\ncontrollers = [\"passive\"]" + scenario + "duration = -1.0\n"),
              HasSubstr("scenario[0].duration: must be > 0"));
  EXPECT_THAT(error_of("[study]\ncontrollers = [\"passive\"]" + scenario + "handling = \"speed\"\n"),
              HasSubstr("scenario[0].handling: must be"));
  EXPECT_THAT(error_of("controllers = [\"passive\"]\n" + scenario), HasSubstr("study: missing key"));
}

}  // namespace
}  // namespace semiactive::study
