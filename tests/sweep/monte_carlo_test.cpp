#include "semiactive/sweep/monte_carlo.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "semiactive/sweep/sweep_run.hpp"
#include "semiactive/sweep/sweep_spec.hpp"
#include "sweep_files.hpp"

namespace semiactive::sweep {
namespace {

using testing::fresh_folder;
using ::testing::HasSubstr;
using testing::write;

MonteCarloParameter parameter(const std::string& key, const std::string& table_text) {
  const toml::table document = toml::parse("p = " + table_text);
  const toml::table table = *document["p"].as_table();
  return parse_monte_carlo_parameter(key, table, "mc.toml");
}

std::vector<double> draws(const MonteCarloParameter& p, std::size_t n, std::uint64_t seed) {
  std::vector<double> out;
  for (const auto& point : draw_monte_carlo({p}, n, seed))
    out.push_back(*point.at(0).value().value<double>());
  return out;
}

double mean(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

double variance(const std::vector<double>& v) {
  const double m = mean(v);
  double s = 0.0;
  for (double x : v) s += (x - m) * (x - m);
  return s / static_cast<double>(v.size() - 1);
}

TEST(MonteCarlo, UniformDrawsHaveTheMomentsOfTheInterval) {
  const std::vector<double> x =
      draws(parameter("a", "{ distribution = 'uniform', low = 2.0, high = 5.0 }"), 20000, 7);
  for (double v : x) {
    EXPECT_GE(v, 2.0);
    EXPECT_LT(v, 5.0);
  }
  // Mean 3.5, variance (b - a)^2 / 12 = 0.75; five standard errors.
  EXPECT_NEAR(mean(x), 3.5, 5.0 * std::sqrt(0.75 / 20000.0));
  EXPECT_NEAR(variance(x), 0.75, 0.05);
}

TEST(MonteCarlo, NormalDrawsHaveTheirMeanAndStandardDeviation) {
  const std::vector<double> x =
      draws(parameter("a", "{ distribution = 'normal', mean = -1.0, std = 0.5 }"), 20000, 3);
  EXPECT_NEAR(mean(x), -1.0, 5.0 * 0.5 / std::sqrt(20000.0));
  EXPECT_NEAR(std::sqrt(variance(x)), 0.5, 0.02);
  // About 68.3 % within one standard deviation.
  double inside = 0;
  for (double v : x) inside += std::abs(v + 1.0) < 0.5 ? 1.0 : 0.0;
  EXPECT_NEAR(inside / 20000.0, 0.6827, 0.02);
}

TEST(MonteCarlo, IntegerBoundsGiveEveryIntegerOfTheClosedInterval) {
  const MonteCarloParameter p = parameter("road.0.seed", "{ distribution = 'uniform', low = 1, high = 4 }");
  std::set<std::int64_t> seen;
  for (const auto& point : draw_monte_carlo({p}, 400, 11)) {
    const auto v = point.at(0).value().value_exact<std::int64_t>();
    ASSERT_TRUE(v.has_value()) << "an integer key stays an integer";
    seen.insert(*v);
  }
  EXPECT_EQ(seen, (std::set<std::int64_t>{1, 2, 3, 4}));
}

TEST(MonteCarlo, ChoiceTakesOnlyTheListedValuesAboutEquallyOften) {
  const MonteCarloParameter p =
      parameter("plant.damper", "{ distribution = 'choice', values = ['ideal', 'er'] }");
  int er = 0;
  for (const auto& point : draw_monte_carlo({p}, 4000, 5)) {
    const std::string v = *point.at(0).value().value<std::string>();
    ASSERT_TRUE(v == "ideal" || v == "er");
    er += v == "er";
  }
  EXPECT_NEAR(er / 4000.0, 0.5, 5.0 * 0.5 / std::sqrt(4000.0));
}

TEST(MonteCarlo, TheSameSeedGivesTheSameSamplesAndAnotherSeedOthers) {
  const MonteCarloParameter p = parameter("a", "{ distribution = 'normal', mean = 0.0, std = 1.0 }");
  EXPECT_EQ(draws(p, 50, 42), draws(p, 50, 42));
  EXPECT_NE(draws(p, 50, 42), draws(p, 50, 43));
}

TEST(MonteCarlo, BadDistributionsAreRejectedNamingTheKey) {
  auto error = [](const std::string& text) {
    try {
      (void)parameter("sensors.seed", text);
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(error("{ distribution = 'gamma' }"),
              HasSubstr("mc.toml: monte_carlo.parameters.\"sensors.seed\""));
  EXPECT_THAT(error("{ distribution = 'uniform', low = 2.0, high = 1.0 }"),
              HasSubstr("\"sensors.seed\".high: must be greater than low"));
  EXPECT_THAT(error("{ distribution = 'normal', mean = 0.0 }"),
              HasSubstr("\"sensors.seed\".std: missing key"));
  EXPECT_THAT(error("{ distribution = 'normal', mean = 0.0, std = 1.0, low = 3 }"),
              HasSubstr("\"sensors.seed\".low: unknown key"));
  EXPECT_THAT(error("{ distribution = 'normal', mean = '0', std = 1.0 }"),
              HasSubstr("\"sensors.seed\".mean: must be a number, got a string"));
  EXPECT_THAT(error("{ distribution = 'choice', values = [] }"),
              HasSubstr("values: must be a non-empty list"));
}

TEST(MonteCarlo, SamplesAreOneMoreDimensionOfTheSweep) {
  const auto dir = fresh_folder("monte_carlo_sweep");
  write(dir / "sweep.toml", R"(
[sweep]
scenarios = ["a.toml"]
controllers = ["passive", "sh-add"]
[grid]
"controllers.sh-add.alpha" = [5.0, 10.0]
[monte_carlo]
samples = 6
seed = 1
[monte_carlo.parameters]
"road.0.seed" = { distribution = "uniform", low = 1, high = 99999 }
sensors.acceleration_noise = { distribution = "normal", mean = 0.05, std = 0.01 }
)");
  const SweepSpec spec = load_sweep_spec(dir / "sweep.toml");
  const std::vector<SweepRun> runs = expand_runs(spec);
  // passive 6 samples, sh-add 2 x 6; each sample's two keys go together.
  EXPECT_EQ(runs.size(), 6u + 12u);
  EXPECT_EQ(spec.varied_keys(), (std::vector<std::string>{"controllers.sh-add.alpha", "road.0.seed",
                                                          "sensors.acceleration_noise"}));
  std::set<std::string> samples;
  for (const SweepRun& r : runs) {
    if (r.controller == "passive")
      samples.insert(r.overrides.at(0).value_text() + r.overrides.at(1).value_text());
  }
  EXPECT_EQ(samples.size(), 6u);
  // A second reading (another worker's) expands into the same runs.
  const std::vector<SweepRun> again = expand_runs(load_sweep_spec(dir / "sweep.toml"));
  ASSERT_EQ(again.size(), runs.size());
  for (std::size_t i = 0; i < runs.size(); ++i) EXPECT_EQ(again[i].id, runs[i].id);
}

TEST(MonteCarlo, AKeyInBothTheGridAndTheSamplesIsRejected) {
  const auto dir = fresh_folder("monte_carlo_both");
  write(dir / "sweep.toml", R"(
[sweep]
scenarios = ["a.toml"]
controllers = ["passive"]
[grid]
"sensors.seed" = [1, 2]
[monte_carlo]
samples = 2
seed = 1
[monte_carlo.parameters]
"sensors.seed" = { distribution = "uniform", low = 1, high = 9 }
)");
  try {
    (void)load_sweep_spec(dir / "sweep.toml");
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("monte_carlo.parameters.\"sensors.seed\": is also a key of [grid]"));
  }
}

}  // namespace
}  // namespace semiactive::sweep
