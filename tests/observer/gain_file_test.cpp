#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "observer_fixtures.hpp"
#include "semiactive/observer/gain_file.hpp"

namespace semiactive {
namespace {

const observer::ObserverGain& gain() {
  return testing::sedan_gain(model::MeasurementSet::production, observer::DesignMethod::riccati);
}

std::string error_of(const nlohmann::json& j) {
  try {
    (void)observer::gain_from_json(j, "bad.json");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(GainFile, RoundTripKeepsTheGainAndItsFigures) {
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / "semiactive_gain_roundtrip.json";
  observer::save_gain(gain(), file);
  const observer::ObserverGain back = observer::load_gain(file);
  EXPECT_EQ((back.L - gain().L).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(back.set, model::MeasurementSet::production);
  EXPECT_EQ(back.method, observer::DesignMethod::riccati);
  EXPECT_DOUBLE_EQ(back.lambda, gain().lambda);
  EXPECT_DOUBLE_EQ(back.gamma, gain().gamma);
  EXPECT_DOUBLE_EQ(back.pole_radius, gain().pole_radius);
  EXPECT_EQ(back.poles.size(), 18u);
  EXPECT_EQ(back.vehicle, "sedan");
  std::filesystem::remove(file);
}

TEST(GainFile, EachKindOfBadFileIsRejectedNamingTheField) {
  const nlohmann::json good = observer::gain_to_json(gain());
  ASSERT_EQ(error_of(good), "");

  nlohmann::json j = good;
  j.erase("lambda");
  EXPECT_EQ(error_of(j), "bad.json: lambda: missing");

  j = good;
  j["L"].erase(j["L"].end() - 1);
  EXPECT_EQ(error_of(j), "bad.json: L: must have 18 rows, got 17");

  j = good;
  j["L"][4].erase(j["L"][4].begin());
  EXPECT_EQ(error_of(j), "bad.json: L[4]: must be a list of 8 numbers");

  j = good;
  j["L"][2][5] = std::numeric_limits<double>::quiet_NaN();  // written as null by JSON
  EXPECT_NE(error_of(j).find("bad.json: L[2][5]: not finite"), std::string::npos) << error_of(j);

  j = good;
  j["ts"] = "fast";
  EXPECT_EQ(error_of(j), "bad.json: ts: must be a number, got string");

  j = good;
  j["measurements"] = "lidar";
  EXPECT_EQ(error_of(j), "bad.json: measurements: must be 'slides' or 'production'");

  j = good;
  j["lambda"] = 1.5;
  EXPECT_EQ(error_of(j), "bad.json: lambda: must be in (0, 1]");

  j = good;
  j["format"] = "other/2";
  EXPECT_NE(error_of(j).find("bad.json: format: expected"), std::string::npos);

  EXPECT_NE(error_of(nlohmann::json::array()).find("must be a JSON object"), std::string::npos);
}

TEST(GainFile, MissingOrMalformedFileIsAClearError) {
  try {
    (void)observer::load_gain("data/observers/missing.json");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "data/observers/missing.json: file not found");
  }
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "semiactive_gain_broken.json";
  std::ofstream(file) << "{ \"format\": ";
  try {
    (void)observer::load_gain(file);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("not valid JSON"), std::string::npos) << e.what();
  }
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace semiactive
