#include "semiactive/sim/scenario_override.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <variant>

#include "semiactive/io/vehicle_file.hpp"
#include "semiactive/sim/scenario.hpp"

namespace semiactive::sim {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

std::filesystem::path iso_c() {
  return io::data_directory() / "scenarios" / "iso-c-50kmh.toml";
}

template <class T>
ScenarioOverride set(const std::string& key, T value) {
  return ScenarioOverride(key, toml::value<T>(value));
}

std::string load_error(const std::vector<ScenarioOverride>& overrides) {
  try {
    load_scenario(iso_c(), overrides);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "no error";
}

TEST(ScenarioOverride, ReplacesAndAddsKeysBeforeTheScenarioIsRead) {
  const Scenario file = load_scenario(iso_c());
  const Scenario changed = load_scenario(
      iso_c(), {set<std::int64_t>("sensors.seed", 42), set<std::int64_t>("road.0.seed", 7),
                set<double>("scenario.speed_kmh", 36.0), set<std::string>("plant.damper", "er")});
  EXPECT_NE(file.sensors.seed, 42u);
  EXPECT_EQ(changed.sensors.seed, 42u);
  EXPECT_EQ(std::get<road::IsoSegment>(changed.road.at(0)).seed, 7u);
  EXPECT_DOUBLE_EQ(changed.speed_mps, 10.0);
  EXPECT_EQ(changed.damper, DamperKind::er);
  // A controller's table that the file does not have is created, and read by the law.
  const Scenario with_settings = load_scenario(iso_c(), {set<double>("controllers.sh-add.alpha", 3.0)});
  ASSERT_TRUE(with_settings.controller_settings("sh-add").has_value());
  EXPECT_DOUBLE_EQ(with_settings.controller_settings("sh-add")->number("alpha"), 3.0);
}

TEST(ScenarioOverride, BadKeysAndValuesGetTheFilesErrors) {
  const std::string file = iso_c().string();
  EXPECT_THAT(load_error({set<std::int64_t>("sensors.sed", 1)}),
              AllOf(HasSubstr(file), HasSubstr("sensors.sed"), HasSubstr("unknown key")));
  EXPECT_THAT(load_error({set<std::string>("sensors.seed", "one")}),
              AllOf(HasSubstr(file), HasSubstr("sensors.seed"), HasSubstr("integer")));
  EXPECT_THAT(load_error({set<double>("scenario.speed_kmh", -5.0)}),
              AllOf(HasSubstr("scenario.speed_kmh"), HasSubstr("must be > 0")));
  EXPECT_THAT(load_error({set<std::int64_t>("road.3.seed", 1)}),
              AllOf(HasSubstr(file), HasSubstr("road.3.seed"), HasSubstr("past the end")));
  EXPECT_THAT(load_error({set<std::int64_t>("scenario.duration.x", 1)}),
              AllOf(HasSubstr("scenario.duration.x"), HasSubstr("not a table")));
}

TEST(ScenarioOverride, ValueTextIsWhatACsvCellShows) {
  EXPECT_EQ(set<std::string>("plant.damper", "er").value_text(), "er");
  EXPECT_EQ(set<std::int64_t>("sensors.seed", 3).value_text(), "3");
  EXPECT_EQ(set<double>("scenario.speed_kmh", 0.5).value_text(), "0.5");
  EXPECT_EQ(set<double>("controllers.lpv-mpc.roll_weight", 0.3).value_text(), "0.3");
  EXPECT_EQ(std::stod(set<double>("scenario.speed_kmh", 1.0 / 3.0).value_text()), 1.0 / 3.0);
}

}  // namespace
}  // namespace semiactive::sim
