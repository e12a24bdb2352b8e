#include "semiactive/control_setup/control_setup.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "semiactive/io/vehicle_file.hpp"
#include "semiactive/realtime_catalogue/realtime_laws.hpp"
#include "semiactive/sim/scenario.hpp"

namespace semiactive::control_setup {
namespace {

using ::testing::HasSubstr;

/// The controller side of a configuration, as a scenario file and a settings text both write it.
const char* const kControllerSide = R"(
[control]
ts = 0.004
measurements = "production"
estimation = "observer"
observer = "kalman"
kalman_road_noise = 2e-3
kalman_force_noise = 50.0

[observer]
lambda = 0.97
mu = 0.1
radius = 0.8

[sensors]
acceleration_noise = 0.05
position_noise = 2e-4

[controllers.skyhook]
sky_damping = 3000.0
)";

std::shared_ptr<const toml::table> parsed(const std::string& text) {
  return std::make_shared<const toml::table>(toml::parse(text));
}

/// Reads `text` as a settings text: only the controller side, the real-time laws.
ControlSetup read_settings_text(const std::string& text) {
  const std::shared_ptr<const toml::table> document = parsed(text);
  io::TomlTable root(*document, "settings text", "");
  ControlSetupReading reading;
  for (const realtime_catalogue::ControllerInfo& law : realtime_catalogue::realtime_controller_catalogue())
    reading.laws.push_back(law.name);
  ControlSetup setup = read_control_setup(root, document, reading);
  root.finish();
  return setup;
}

std::string error_of(const std::string& text) {
  try {
    read_settings_text(text);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "no error";
}

TEST(ControlSetup, AScenarioAndASettingsTextReadTheSameControllerSide) {
  // One reader for both: the scenario's controller side is what the settings text alone gives.
  const auto file = std::filesystem::temp_directory_path() / "semiactive_control_setup_scenario.toml";
  std::string side = kControllerSide;
  const std::string noise = "position_noise = 2e-4\n";
  side.insert(side.find(noise) + noise.size(), "seed = 4\n");  // a key only the simulator reads
  std::ofstream(file) << "[scenario]\nname = \"side\"\nvehicle = \""
                      << (io::data_directory() / "vehicles" / "sedan.toml").string()
                      << "\"\nspeed_kmh = 50.0\nduration = 1.0\n"
                      << side;
  const sim::Scenario scenario = sim::load_scenario(file);
  const ControlSetup from_scenario = scenario.control_setup();
  const ControlSetup from_text = read_settings_text(kControllerSide);

  EXPECT_EQ(scenario.sensors.seed, 4u);
  EXPECT_EQ(from_scenario.ts, from_text.ts);
  EXPECT_EQ(from_text.ts, 0.004);
  EXPECT_EQ(from_scenario.measurements, from_text.measurements);
  EXPECT_EQ(from_text.measurements, model::MeasurementSet::production);
  EXPECT_EQ(from_scenario.acceleration_noise, from_text.acceleration_noise);
  EXPECT_EQ(from_scenario.position_noise, from_text.position_noise);
  EXPECT_EQ(from_scenario.estimation, from_text.estimation);
  EXPECT_EQ(from_scenario.observer, from_text.observer);
  EXPECT_EQ(from_text.observer, ObserverKind::kalman);
  EXPECT_EQ(from_scenario.observer_design.lambda, from_text.observer_design.lambda);
  EXPECT_EQ(from_text.observer_design.lambda, 0.97);
  EXPECT_EQ(from_scenario.observer_design.mu, from_text.observer_design.mu);
  EXPECT_EQ(from_scenario.observer_design.radius, from_text.observer_design.radius);
  EXPECT_EQ(from_scenario.kalman.road_noise, from_text.kalman.road_noise);
  EXPECT_EQ(from_scenario.kalman.force_noise, from_text.kalman.force_noise);
  EXPECT_EQ(from_text.kalman.force_noise, 50.0);
  ASSERT_TRUE(from_scenario.controller_settings("skyhook").has_value());
  ASSERT_TRUE(from_text.controller_settings("skyhook").has_value());
  EXPECT_EQ(from_text.controller_settings("skyhook")->number("sky_damping"), 3000.0);
}

TEST(ControlSetup, ASettingsTextRefusesWhatOnlyASimulatorReads) {
  // The simulator's keys of [sensors] and its tables are errors naming them, not silently ignored.
  EXPECT_THAT(error_of("[sensors]\nacceleration_noise = 0.1\nseed = 3\n"), HasSubstr("sensors.seed"));
  EXPECT_THAT(error_of("[sensors]\nposition_bias = 0.001\n"), HasSubstr("sensors.position_bias"));
  EXPECT_THAT(error_of("[plant]\nstep = 0.001\n"), HasSubstr("settings text: plant"));
  EXPECT_THAT(error_of("[sensors]\nposition_noise = -1.0\n"),
              HasSubstr("settings text: sensors.position_noise: must be >= 0"));
  EXPECT_EQ(error_of("[sensors]\nacceleration_noise = 0.1\n"), "no error");
}

TEST(ControlSetup, TheCarsErDampersAreReadAndEachCoefficientChecked) {
  // [control.er_damper]: the ER force law the filter and the laws model, over the law's defaults.
  const ControlSetup er = read_settings_text("[control]\n[control.er_damper]\nfc = 520.0\nk1 = 2.0\n");
  ASSERT_TRUE(er.er_damper.has_value());
  EXPECT_EQ(er.er_damper->fc, 520.0);
  EXPECT_EQ(er.er_damper->k1, 2.0);
  EXPECT_EQ(er.er_damper->c1, model::ErDamperLaw{}.c1);
  EXPECT_TRUE(er.kalman_plant_force_law);
  EXPECT_FALSE(read_settings_text("[control]\nts = 0.005\n").er_damper.has_value());
  EXPECT_THAT(error_of("[control.er_damper]\nc1 = 0.0\n"),
              HasSubstr("settings text: control.er_damper.c1: must be a finite number > 0"));
  EXPECT_THAT(error_of("[control.er_damper]\nfc = -1.0\n"), HasSubstr("control.er_damper.fc: must be"));
  // A law's model of the damper takes what the plant's damper takes: no negative deflection gain.
  EXPECT_THAT(error_of("[control.er_damper]\nk1 = -2.0\n"),
              HasSubstr("settings text: control.er_damper.k1: must be a finite number >= 0"));
  // No yield force: the damping-to-duty-cycle map would divide by zero (the plant's damper refuses it too).
  EXPECT_THAT(error_of("[control.er_damper]\nfc = 0.0\n"),
              HasSubstr("control.er_damper.fc: must be a finite number > 0"));
  EXPECT_THAT(error_of("[control.er_damper]\ncl = 1.0\n"), HasSubstr("control.er_damper.cl"));
  EXPECT_THAT(error_of("[control]\nkalman_force_law = \"cubic\"\n"), HasSubstr("control.kalman_force_law"));
  EXPECT_THAT(error_of("[control]\nobserver = \"gain\"\nkalman_force_law = \"linear\"\n"),
              HasSubstr("control.kalman_force_law: is a setting of observer = \"kalman\""));
}

TEST(ControlSetup, AControllerTableMustNameALawOfTheReader) {
  // The settings text knows the real-time laws: a table of the offline optimal-mpc is no law of it.
  EXPECT_THAT(error_of("[controllers.optimal-mpc]\nhorizon = 10\n"),
              HasSubstr("controllers.optimal-mpc: no controller of this name (known: passive"));
  EXPECT_THAT(error_of("[controllers.skyhok]\n"), HasSubstr("controllers.skyhok: no controller"));
  EXPECT_THAT(error_of("[controllers]\nskyhook = 1\n"), HasSubstr("controllers.skyhook"));
}

TEST(ControlSetup, DefaultsAreTheScenariosDefaults) {
  // Nothing written: the defaults a scenario without these tables has (its estimation default aside).
  const ControlSetup setup = read_settings_text("");
  const sim::Scenario scenario;
  EXPECT_EQ(setup.ts, scenario.ts);
  EXPECT_EQ(setup.measurements, scenario.sensors.set);
  EXPECT_EQ(setup.estimation, Estimation::true_state);
  EXPECT_EQ(setup.observer, scenario.observer);
  EXPECT_EQ(setup.observer_design.lambda, observer::default_lambda(model::MeasurementSet::slides));
  EXPECT_FALSE(setup.controller_settings("skyhook").has_value());
}

TEST(ControlSetup, ALawsTableThatIsNotATableIsAnErrorNotTheDefaults) {
  // A document built in code (as the C interface builds one from its config) has not been through the
  // reader's check: the lookup of a law's table itself refuses a value that is not a table.
  for (const char* text : {"controllers = 3\n", "[controllers]\nskyhook = \"soft\"\n"}) {
    const auto document = std::make_shared<const toml::table>(toml::parse(text));
    try {
      controller_settings(document, "settings text", "skyhook");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const std::invalid_argument& e) {
      EXPECT_THAT(e.what(), HasSubstr("settings text: controllers")) << text;
      EXPECT_THAT(e.what(), HasSubstr("table")) << text;
    }
  }
  const auto none = std::make_shared<const toml::table>(toml::parse("[controllers.hybrid]\nalpha = 0.5\n"));
  EXPECT_FALSE(controller_settings(none, "settings text", "skyhook").has_value());
  EXPECT_TRUE(controller_settings(none, "settings text", "hybrid").has_value());
}

}  // namespace
}  // namespace semiactive::control_setup
