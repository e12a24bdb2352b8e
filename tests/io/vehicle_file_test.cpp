#include "semiactive/io/vehicle_file.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

namespace semiactive::io {
namespace {

std::string sedan_text() {
  std::ifstream in(data_directory() / "vehicles" / "sedan.toml");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Writes the sedan with one textual replacement and returns the error message of loading it.
std::string load_error(const std::string& pattern, const std::string& replacement) {
  const std::string text = std::regex_replace(sedan_text(), std::regex(pattern), replacement);
  const auto file = std::filesystem::temp_directory_path() / "semiactive_bad_vehicle.toml";
  std::ofstream(file) << text;
  try {
    load_vehicle(file);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "no error";
}

using ::testing::HasSubstr;

TEST(VehicleFile, LoadsTheSedan) {
  const model::VehicleParameters p = load_vehicle(data_directory() / "vehicles" / "sedan.toml");
  EXPECT_EQ(p.name, "sedan");
  EXPECT_DOUBLE_EQ(p.sprung_mass, 1380.0);
  EXPECT_DOUBLE_EQ(p.rear.unsprung_mass, 35.5);
  EXPECT_DOUBLE_EQ(p.rear.nominal_damping, 1620.0);
  EXPECT_DOUBLE_EQ(p.damper.c_max, 4000.0);
}

TEST(VehicleFile, RejectsEachKindOfError) {
  const std::string file = "semiactive_bad_vehicle.toml";
  struct Case {
    std::string pattern, replacement, expected;
  };
  const Case cases[] = {
      {"sprung_mass = 1380.0", "", "body.sprung_mass: missing key"},
      {"sprung_mass = 1380.0", "sprung_mass = 1380.0\nsprung_masss = 1.0", "body.sprung_masss: unknown key"},
      {"sprung_mass = 1380.0", "sprung_mass = \"heavy\"", "body.sprung_mass: must be a number, got a string"},
      {"sprung_mass = 1380.0", "sprung_mass = 0.0", "body.sprung_mass: must be a finite number > 0"},
      {"c_min = 300.0", "c_min = 5000.0", "damper.c_min: must not exceed damper.c_max"},
      {"c_min = 300.0", "c_min = -10.0", "damper.c_min: must be a finite number >= 0"},
      {"nominal_damping = 1290.0", "nominal_damping = 4500.0", "front.nominal_damping: must lie inside"},
      {"\\[rear\\]", "[rear]\nextra = 1", "rear.extra: unknown key"},
      {"\\[damper\\]", "[damper]\n[damper]", "TOML syntax error"},
  };
  for (const Case& c : cases) {
    const std::string message = load_error(c.pattern, c.replacement);
    EXPECT_THAT(message, HasSubstr(file)) << c.expected;
    EXPECT_THAT(message, HasSubstr(c.expected)) << message;
  }
}

TEST(VehicleFile, MissingFileIsNamed) {
  try {
    load_vehicle("no/such/car.toml");
    FAIL() << "no error";
  } catch (const std::exception& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("no/such/car.toml: file not found"));
  }
}

}  // namespace
}  // namespace semiactive::io
