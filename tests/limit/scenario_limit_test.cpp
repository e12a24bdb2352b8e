#include "semiactive/limit/scenario_limit.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "../support/fresh_folder.hpp"
#include "limit_fixture.hpp"
#include "semiactive/io/vehicle_file.hpp"
#include "semiactive/limit/limit_files.hpp"
#include "semiactive/run/closed_loop_run.hpp"

namespace semiactive::limit {
namespace {

std::filesystem::path class_c_file() {
  return io::data_directory() / "scenarios" / "iso-c-50kmh.toml";
}

sim::Scenario short_class_c(double duration, std::vector<sim::ScenarioOverride> more = {}) {
  more.emplace_back("scenario.duration", toml::value<double>(duration));
  return sim::load_scenario(class_c_file(), more);
}

ScenarioLimitSettings few_starts() {
  ScenarioLimitSettings s;
  s.start_laws = {"skyhook", "groundhook", "sh-add"};
  s.scp.max_iterations = 12;
  return s;
}

nlohmann::json without_timing(nlohmann::json metrics) {
  for (auto it = metrics.begin(); it != metrics.end();)
    it = it.key().rfind("controller_time", 0) == 0 ? metrics.erase(it) : std::next(it);
  return metrics;
}

TEST(ScenarioLimit, IsNeverWorseThanPassiveOrAnyLawItStartedFrom) {
  const ScenarioLimitProblem problem(short_class_c(1.0), few_starts());
  ASSERT_EQ(problem.law_names().size(), 4u);
  EXPECT_EQ(problem.law_names().front(), "passive");
  for (double lambda : {0.0, 30.0}) {
    const ScenarioLimit l = problem.solve(lambda);
    ASSERT_EQ(l.starts.size(), 4u);
    for (const LimitStart& s : l.starts) EXPECT_LE(l.cost, s.cost) << s.name << " lambda " << lambda;
    EXPECT_TRUE(l.starts.front().refined);  // passive is always refined
    EXPECT_LT(l.cost, 0.8 * l.starts.front().cost);
    // Comfort alone: better RMS heave acceleration than every law.
    if (lambda == 0.0) {
      for (const metrics::ClosedLoopMetrics& m : problem.law_metrics())
        EXPECT_LT(l.metrics.heave_acceleration_rms, m.heave_acceleration_rms);
    }
    const model::DampingBounds& b = problem.plant().bounds();
    for (const model::CornerVector& c : l.commands) {
      ASSERT_GE(c.minCoeff(), b.c_min);
      ASSERT_LE(c.maxCoeff(), b.c_max);
    }
    // Dissipativity: the plant's dampers only take energy out, and the replay counted no clamped command.
    EXPECT_GT(l.metrics.dissipated_energy, 0.0);
    EXPECT_EQ(l.metrics.commands_outside_bounds, 0);
  }
}

TEST(ScenarioLimit, ALawsSequencePlayedOpenLoopCostsWhatItsClosedLoopRunMeasured) {
  const ScenarioLimitProblem problem(short_class_c(1.0), few_starts());
  for (const ComfortWeighting w : {ComfortWeighting::flat, ComfortWeighting::wk}) {
    const LimitObjective objective(problem.plant(), problem.scenario().steps(), w, 0.0);
    for (std::size_t i = 0; i < problem.law_names().size(); ++i) {
      const Trajectory t = simulate(problem.plant(), objective, problem.law_sequences()[i]);
      // The objective's comfort term is the square of the metric, from the same samples: equal to rounding
      // (the plant's and the limit's RK4 steps, the filter as biquads or as one state-space system).
      const double metric = comfort_of(problem.law_metrics()[i], w);
      EXPECT_NEAR(std::sqrt(t.comfort_mean_square), metric, 1e-12 * metric)
          << problem.law_names()[i] << " " << to_string(w);
    }
  }
}

TEST(ScenarioLimit, ReplayingItsCommandFileInTheClosedLoopGivesItsMetrics) {
  const std::filesystem::path folder = semiactive::testing::fresh_folder("limit_replay");
  const ScenarioLimitProblem problem(short_class_c(1.0), few_starts());
  const ScenarioLimit l = problem.solve(10.0);
  const std::vector<ScenarioLimit> front = {l};
  const LimitFiles files = save_limit(folder, problem, l, front);
  ASSERT_TRUE(std::filesystem::exists(files.front_json));
  // The objective's comfort term is the square of the metric the replay reports (W_k, the default).
  EXPECT_NEAR(std::sqrt(l.comfort_mean_square), l.metrics.heave_acceleration_wk_rms,
              1e-12 * l.metrics.heave_acceleration_wk_rms);
  const sim::Scenario replayed = short_class_c(
      1.0,
      {sim::ScenarioOverride("controllers.replay.file", toml::value<std::string>(files.commands.string()))});
  const run::RunRecord record = run::run_scenario(replayed, "replay");
  EXPECT_EQ(without_timing(record.metrics.to_json()), without_timing(l.metrics.to_json()));
  EXPECT_EQ(record.metrics.fallback_steps, 0);
}

TEST(ScenarioLimit, FrontRefinesEveryStartFirstThenOnlyTheBestAndStaysNoWorseThanAnyStart) {
  const ScenarioLimitProblem problem(short_class_c(0.5), few_starts());
  const std::vector<ScenarioLimit> front = limit_front(problem, {0.0, 10.0});
  ASSERT_EQ(front.size(), 2u);
  const auto refined = [](const ScenarioLimit& l) {
    return std::count_if(l.starts.begin(), l.starts.end(), [](const LimitStart& s) { return s.refined; });
  };
  EXPECT_EQ(refined(front[0]), 2);  // passive and the best law
  EXPECT_EQ(refined(front[1]), 1);
  EXPECT_EQ(front[1].starts.back().name, "previous point");
  for (const ScenarioLimit& l : front)
    for (const LimitStart& s : l.starts)
      EXPECT_LE(l.cost, s.cost) << s.name << " lambda " << l.tyre_load_weight;
}

TEST(ScenarioLimit, ARunTooLongForItIsAnErrorNamingFileAndKey) {
  try {
    const ScenarioLimitProblem problem(short_class_c(150.0), few_starts());
    FAIL() << "took a 150 s run";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("iso-c-50kmh.toml: scenario.duration: 150 s gives 30000 control periods"),
              std::string::npos)
        << m;
    EXPECT_NE(m.find("at most 24000"), std::string::npos) << m;
    EXPECT_NE(m.find("90 kB a period with comfort_weighting wk: 2700 MB"), std::string::npos) << m;
  }
}

TEST(ScenarioLimit, FrontWeightsStartAtComfortAloneAndGrow) {
  const std::vector<double> w = front_weights(6);
  ASSERT_EQ(w.size(), 6u);
  EXPECT_EQ(w[0], 0.0);
  EXPECT_DOUBLE_EQ(w[1], 0.1);
  EXPECT_DOUBLE_EQ(w[5], 1000.0);
  for (std::size_t i = 1; i < w.size(); ++i) EXPECT_GT(w[i], w[i - 1]);
  EXPECT_THROW(front_weights(1), std::invalid_argument);
}

}  // namespace
}  // namespace semiactive::limit
