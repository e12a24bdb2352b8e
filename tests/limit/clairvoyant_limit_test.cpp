#include "semiactive/limit/clairvoyant_limit.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "limit_fixture.hpp"

namespace semiactive::limit {
namespace {

using testing::class_c;
using testing::PlantOf;
using testing::random_commands;

std::vector<model::CornerVector> passive(const LimitPlant& plant, long periods) {
  return std::vector<model::CornerVector>(static_cast<std::size_t>(periods), plant.bounds().nominal);
}

void expect_in_bounds(const std::vector<model::CornerVector>& u, const model::DampingBounds& b) {
  for (const model::CornerVector& c : u) {
    ASSERT_TRUE(c.allFinite());
    ASSERT_GE(c.minCoeff(), b.c_min);
    ASSERT_LE(c.maxCoeff(), b.c_max);
  }
}

TEST(ClairvoyantLimit, LowersTheObjectiveFromPassiveAndFromAnyStartInsideTheBounds) {
  for (const auto& [kind, tau] :
       {std::pair{sim::DamperKind::ideal, 0.0}, std::pair{sim::DamperKind::ideal, 0.01},
        std::pair{sim::DamperKind::er, 0.01}}) {
    SCOPED_TRACE(std::string(kind == sim::DamperKind::ideal ? "ideal" : "er") + " tau " +
                 std::to_string(tau));
    const sim::Scenario s = class_c(1.0, kind, tau);
    const PlantOf f(s);
    LimitSettings settings;
    settings.tyre_load_weight = 10.0;
    settings.max_iterations = 15;
    for (const std::vector<model::CornerVector>& start :
         {passive(f.plant, s.steps()), random_commands(s.steps(), f.plant.bounds(), 5, 4)}) {
      const LimitResult r = improve(f.plant, start, settings);
      const LimitObjective objective(f.plant, s.steps(), settings.comfort_weighting, 10.0);
      EXPECT_EQ(r.info.initial_cost, simulate(f.plant, objective, start).cost);
      EXPECT_LT(r.info.cost, 0.9 * r.info.initial_cost) << r.info.stop;  // far better than its start
      EXPECT_GE(r.info.accepted, 1);
      EXPECT_EQ(r.commands.size(), start.size());
      expect_in_bounds(r.commands, f.plant.bounds());
      // The reported cost is that of the returned sequence on the plant.
      EXPECT_DOUBLE_EQ(simulate(f.plant, objective, r.commands).cost, r.info.cost);
    }
  }
}

/// First-order optimality of the result, checked on the true objective by finite differences of single
/// commands (independent of the LQ model): interior commands have a small derivative, commands at a bound
/// one that points outwards.
TEST(ClairvoyantLimit, ResultSatisfiesTheFirstOrderConditionsOfTheBoundedProblem) {
  const sim::Scenario s = class_c(0.5, sim::DamperKind::ideal, 0.01);
  const PlantOf f(s);
  LimitSettings settings;
  settings.tyre_load_weight = 10.0;
  settings.max_iterations = 60;
  settings.tolerance = 1e-10;
  settings.min_radius = 1e-3;
  const LimitResult r = improve(f.plant, passive(f.plant, s.steps()), settings);
  const LimitObjective objective(f.plant, s.steps(), settings.comfort_weighting, 10.0);
  const auto cost = [&](const std::vector<model::CornerVector>& u) {
    return simulate(f.plant, objective, u).cost;
  };
  const model::DampingBounds& b = f.plant.bounds();
  // The gradient's scale: the derivative of J in a command of passive's run.
  const std::vector<model::CornerVector> p = passive(f.plant, s.steps());
  double scale = 0.0;
  for (std::size_t k = 0; k < p.size(); k += 10) {
    std::vector<model::CornerVector> q = p;
    q[k](0) += 1.0;
    scale = std::max(scale, std::fabs(cost(q) - cost(p)));
  }
  ASSERT_GT(scale, 0.0);
  int interior = 0, at_bound = 0;
  const double J = r.info.cost;
  for (std::size_t k = 0; k + 5 < r.commands.size(); k += 7) {
    for (int c = 0; c < model::kCorners; ++c) {
      const double v = r.commands[k](c), h = 0.5;
      std::vector<model::CornerVector> up = r.commands, down = r.commands;
      if (v - b.c_min < 2 * h) {  // at c_min: raising it must not lower J
        up[k](c) = v + h;
        EXPECT_GT(cost(up) - J, -0.02 * scale * h) << "k " << k << " corner " << c;
        ++at_bound;
      } else if (b.c_max - v < 2 * h) {
        down[k](c) = v - h;
        EXPECT_GT(cost(down) - J, -0.02 * scale * h) << "k " << k << " corner " << c;
        ++at_bound;
      } else {
        up[k](c) = v + h;
        down[k](c) = v - h;
        const double slope = (cost(up) - cost(down)) / (2 * h);
        EXPECT_LT(std::fabs(slope), 0.02 * scale) << "k " << k << " corner " << c << " u " << v;
        ++interior;
      }
    }
  }
  EXPECT_GT(at_bound, 0);  // a semi-active optimum switches: some commands sit on the bounds
  EXPECT_GT(interior + at_bound, 50);
}

TEST(ClairvoyantLimit, RejectsBadSettingsNamingThem) {
  LimitSettings s;
  s.tyre_load_weight = -1.0;
  EXPECT_THROW(check(s), std::invalid_argument);
  try {
    check(s);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("tyre_load_weight"), std::string::npos);
  }
  s = {};
  s.max_iterations = 0;
  EXPECT_THROW(check(s), std::invalid_argument);
  s = {};
  s.min_radius = 0.0;
  EXPECT_THROW(check(s), std::invalid_argument);
  try {
    comfort_weighting_from("iso", "study.toml: limit.comfort_weighting");
    FAIL() << "took \"iso\"";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "study.toml: limit.comfort_weighting: must be \"flat\" or \"wk\", got \"iso\"");
  }
  EXPECT_EQ(comfort_weighting_from("flat", "x"), ComfortWeighting::flat);
  EXPECT_EQ(comfort_weighting_from("wk", "x"), ComfortWeighting::wk);
}

}  // namespace
}  // namespace semiactive::limit
