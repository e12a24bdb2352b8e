#include "semiactive/sim/scenario.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "semiactive/io/vehicle_file.hpp"

namespace semiactive::sim {
namespace {

using ::testing::HasSubstr;

std::filesystem::path scenario_path(const std::string& name) {
  return io::data_directory() / "scenarios" / name;
}

std::string text_of(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The slides' scenario with one textual change, written beside it so relative paths still work.
std::string load_error(const std::string& pattern, const std::string& replacement) {
  const std::string text =
      std::regex_replace(text_of(scenario_path("slides-bumps.toml")), std::regex(pattern), replacement,
                         std::regex_constants::format_first_only);
  const auto file = std::filesystem::temp_directory_path() / "semiactive_bad_scenario.toml";
  std::ofstream(file) << std::regex_replace(text, std::regex("\\.\\./vehicles/sedan\\.toml"),
                                            (io::data_directory() / "vehicles" / "sedan.toml").string());
  try {
    load_scenario(file);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "no error";
}

TEST(Scenario, LoadsTheShippedScenarios) {
  const Scenario s = load_scenario(scenario_path("slides-bumps.toml"));
  EXPECT_EQ(s.name, "slides-bumps");
  EXPECT_NEAR(s.speed_mps, 20.0, 1e-12);
  EXPECT_EQ(s.road.size(), 2u);
  EXPECT_EQ(s.steps(), 1400);
  EXPECT_EQ(s.vehicle.name, "sedan");
  for (const char* f : {"iso-c-50kmh.toml", "iso-a-100kmh.toml"})
    EXPECT_NO_THROW(load_scenario(scenario_path(f))) << f;
}

TEST(Scenario, RejectsBadFilesNamingFileKeyAndReason) {
  struct Case {
    std::string pattern, replacement, expected;
  };
  const Case cases[] = {
      {"speed_kmh = 72.0", "", "scenario.speed_kmh: missing key"},
      {"speed_kmh = 72.0", "speed_kmh = -5.0", "scenario.speed_kmh: must be > 0"},
      {"speed_kmh = 72.0", "speed_kmh = \"fast\"", "scenario.speed_kmh: must be a number, got a string"},
      {"duration = 7.0", "duration = 7.0\nlength = 3", "scenario.length: unknown key"},
      {"measurements = \"slides\"", "measurements = \"lidar\"",
       "control.measurements: unknown measurement set"},
      {"estimation = \"true-state\"", "estimation = \"psychic\"", "control.estimation: must be"},
      {"damper = \"ideal\"", "damper = \"hydraulic\"", "plant.damper: must be \"ideal\" or \"er\""},
      {"step = 0.001", "step = 0.003", "control.ts: must be a whole multiple of plant.step"},
      {"type = \"bump\"", "type = \"pothole\"", "road[0].type: must be \"bump\", \"iso\" or \"csv\""},
      {"length = 5.0", "length = -5.0", "road[0].type: road segment 'bump': length_m"},
      {"tracks = \"both\"", "tracks = \"middle\"", "road[0].tracks: must be"},
      {"acceleration_noise = 0.0", "acceleration_noise = -1.0", "sensors.acceleration_noise: must be >= 0"},
      {"\\[plant\\]", "[plant]\n[plant]", "TOML syntax error"},
  };
  for (const Case& c : cases) {
    const std::string message = load_error(c.pattern, c.replacement);
    EXPECT_THAT(message, HasSubstr("semiactive_bad_scenario.toml")) << c.expected;
    EXPECT_THAT(message, HasSubstr(c.expected)) << message;
  }
}

TEST(Scenario, BadVehicleIsNamedThroughTheScenario) {
  const std::string message = load_error("vehicle = \"[^\"]*\"", "vehicle = \"no/such/car.toml\"");
  EXPECT_THAT(message, HasSubstr("scenario.vehicle"));
  EXPECT_THAT(message, HasSubstr("file not found"));
}

}  // namespace
}  // namespace semiactive::sim
