#include <gtest/gtest.h>

#include <filesystem>

#include "cli_runner.hpp"
#include "semiactive/io/vehicle_file.hpp"
#include "semiactive/model/full_car_model.hpp"
#include "semiactive/observer/extended_observer.hpp"
#include "semiactive/observer_design/gain_file.hpp"
#include "semiactive/observer_design/observer_design.hpp"

namespace semiactive {
namespace {

TEST(ObserverCommand, DesignWritesAUsableGainAndASummary) {
  if (!observer_design::lmi_design_available())
    GTEST_SKIP() << "semiactive was built without CSDP: the LMI design is unavailable";
  const std::filesystem::path out =
      std::filesystem::temp_directory_path() / "semiactive_observer_cli_gain.json";
  std::filesystem::remove(out);
  const auto result = testing::run_cli(
      "observer design --vehicle data/vehicles/sedan.toml --measurements production --lambda 0.98 --mu 0.35 "
      "--radius 0.6 --noise-accel 0.05 --noise-position 0.0005 --method lmi --out " +
      out.string());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  for (const char* text : {"detectable", "method lmi", "CSDP: success", "gamma", "Lyapunov", "max |z|"}) {
    EXPECT_NE(result.output.find(text), std::string::npos) << text << "\n" << result.output;
  }
  const observer::ObserverGain gain = observer_design::load_gain(out);
  EXPECT_EQ(gain.set, model::MeasurementSet::production);
  EXPECT_DOUBLE_EQ(gain.lambda, 0.98);
  EXPECT_LT(gain.disk_distance, gain.radius);
  EXPECT_LE(gain.h2_norm, gain.gamma * (1 + 1e-6));
  const model::FullCarModel car(io::load_vehicle("data/vehicles/sedan.toml"));
  EXPECT_NO_THROW(observer::ExtendedObserver(car, gain));
  std::filesystem::remove(out);
}

TEST(ObserverCommand, UndetectableConfigurationIsRefused) {
  const std::filesystem::path out =
      std::filesystem::temp_directory_path() / "semiactive_observer_cli_refused.json";
  std::filesystem::remove(out);
  const auto result =
      testing::run_cli("observer design --measurements production --lambda 1 --out " + out.string());
  EXPECT_NE(result.exit_code, 0);
  EXPECT_NE(result.output.find("observer design refused"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("unobservable mode at z = 1"), std::string::npos) << result.output;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(ObserverCommand, RiccatiMethodNeedsNoSdp) {
  const std::filesystem::path out =
      std::filesystem::temp_directory_path() / "semiactive_observer_cli_riccati.json";
  const auto result =
      testing::run_cli("observer design --measurements slides --method riccati --out " + out.string());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_EQ(observer_design::load_gain(out).method, observer::DesignMethod::riccati);
  std::filesystem::remove(out);
}

}  // namespace
}  // namespace semiactive
