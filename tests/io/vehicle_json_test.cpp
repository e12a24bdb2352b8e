#include "semiactive/io/vehicle_json.hpp"

#include <gtest/gtest.h>

#include <sstream>

#include "semiactive/io/toml_table.hpp"
#include "semiactive/io/vehicle_file.hpp"

namespace semiactive::io {
namespace {

/// The file itself as JSON (toml++'s formatter), integers written as numbers like the parameters are.
nlohmann::json file_as_json(const std::filesystem::path& file) {
  std::ostringstream text;
  text << toml::json_formatter{parse_toml_file(file)};
  return nlohmann::json::parse(text.str());
}

void expect_same_numbers(const nlohmann::json& expected, const nlohmann::json& actual,
                         const std::string& path) {
  ASSERT_EQ(expected.type() == nlohmann::json::value_t::object, actual.is_object()) << path;
  if (expected.is_object()) {
    ASSERT_EQ(expected.size(), actual.size()) << path;
    for (const auto& [key, value] : expected.items()) {
      ASSERT_TRUE(actual.contains(key)) << path << "." << key;
      expect_same_numbers(value, actual.at(key), path + "." + key);
    }
  } else if (expected.is_number()) {
    EXPECT_EQ(expected.get<double>(), actual.get<double>()) << path;
  } else {
    EXPECT_EQ(expected, actual) << path;
  }
}

TEST(VehicleJson, HasTheKeysAndValuesOfEveryVehicleFile) {
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(data_directory() / "vehicles")) {
    if (entry.path().extension() != ".toml") continue;
    ++files;
    expect_same_numbers(file_as_json(entry.path()), vehicle_to_json(load_vehicle(entry.path())),
                        entry.path().filename().string());
  }
  EXPECT_GT(files, 0);
}

}  // namespace
}  // namespace semiactive::io
