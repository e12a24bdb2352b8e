#include "semiactive/sim/scenario.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <tuple>

#include "semiactive/io/vehicle_file.hpp"
#include "semiactive/sim/observer_estimator.hpp"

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
  // A folder per test: ctest runs the tests of this file in parallel.
  const auto folder = std::filesystem::temp_directory_path() /
                      ::testing::UnitTest::GetInstance()->current_test_info()->name();
  std::filesystem::create_directories(folder);
  const auto file = folder / "semiactive_bad_scenario.toml";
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
      {"type = \"bump\"", "type = \"pothole\"",
       "road[0].type: must be \"bump\", \"iso\", \"csv\" or \"crg\""},
      {"length = 5.0", "length = -5.0", "road[0].length: road segment 'bump': length_m"},
      {"tracks = \"both\"", "tracks = \"middle\"", "road[0].tracks: must be"},
      {"acceleration_noise = 0.0", "acceleration_noise = -1.0", "sensors.acceleration_noise: must be >= 0"},
      {"\\[plant\\]", "[plant]\n[plant]", "TOML syntax error"},
      {"estimation = \"true-state\"", "estimation = \"observer\"\nobserver = \"oracle\"",
       "control.observer: must be \"gain\" or \"kalman\", got \"oracle\""},
      {"estimation = \"true-state\"", "observer = \"kalman\"\nkalman_road_noise = 0.0",
       "control.kalman_road_noise: must be > 0"},
      {"estimation = \"true-state\"", "observer = \"kalman\"\nkalman_road_noise = \"big\"",
       "control.kalman_road_noise: must be a number"},
      {"estimation = \"true-state\"", "observer = \"kalman\"\nkalman_state_noise = -1e-3",
       "control.kalman_state_noise: must be >= 0"},
      {"estimation = \"true-state\"", "observer = \"kalman\"\nkalman_force_noise = -5.0",
       "control.kalman_force_noise: must be >= 0"},
      {"estimation = \"true-state\"", "observer = \"gain\"\nkalman_road_noise = 1e-3",
       "control.kalman_road_noise: is a setting of observer = \"kalman\""},
      {"estimation = \"true-state\"", "observer = \"kalman\"\nobserver_gain = \"g.json\"",
       "control.observer_gain: is a gain file, not used by observer = \"kalman\""},
      {"estimation = \"true-state\"", "observer = \"kalman\"\nkalman_noise = 1e-3",
       "control.kalman_noise: unknown key"},
  };
  for (const Case& c : cases) {
    const std::string message = load_error(c.pattern, c.replacement);
    EXPECT_THAT(message, HasSubstr("semiactive_bad_scenario.toml")) << c.expected;
    EXPECT_THAT(message, HasSubstr(c.expected)) << message;
  }
}

TEST(Scenario, RejectsWhatWouldSlipThroughNamingTheRightKey) {
  struct Case {
    std::string pattern, replacement, expected;
  };
  const Case cases[] = {
      // The name is the output folder: no way out of it.
      {"name = \"slides-bumps\"", "name = \"../../escape\"", "scenario.name: must be 1 to 100 letters"},
      {"name = \"slides-bumps\"", "name = \"a/b\"", "scenario.name: must be 1 to 100 letters"},
      {"name = \"slides-bumps\"", "name = \"\"", "scenario.name: must be 1 to 100 letters"},
      // A misspelt controller table would run the law with its defaults.
      {"\\[sensors\\]", "[controllers.lpv_mpc]\nhorizon = 5\n[sensors]",
       "controllers.lpv_mpc: no controller of this name (known: passive"},
      // The observer's settings each name their own key.
      {"estimation = \"true-state\"", "estimation = \"true-state\"\n[observer]\nlambda = 2.0",
       "observer.lambda: observer design: lambda must be in (0, 1]"},
      {"estimation = \"true-state\"", "estimation = \"true-state\"\n[observer]\nradius = 0.5\nmu = 0.6",
       "observer.radius: observer design: the disk"},
      {"estimation = \"true-state\"", "estimation = \"true-state\"\n[observer]\nmethod = \"guess\"",
       "observer.method:"},
      // Sizes against a stated limit, not std::bad_alloc or an empty signal later.
      {"duration = 7.0", "duration = 1e7", "scenario.duration: must be at most 3600 s"},
      {"duration = 7.0", "duration = 0.001", "scenario.duration: gives 0 control steps"},
      {"type = \"bump\"\nstart = 20.0 .*\nlength = 5.0 .*\nheight = 0.05 .*\ntracks = \"both\"",
       "type = \"iso\"\nclass = \"C\"\nlength = 1e12\n", "road[0].length: road segment 'iso': length_m"},
      {"damper = \"ideal\"", "damper = \"ideal\"\ntyre_contact = 1",
       "plant.tyre_contact: must be true or false"},
      // Faults: each key checked.
      {"\\[sensors\\]", "[[fault]]\ntype = \"gremlin\"\n[sensors]", "fault[0].type: must be one of"},
      {"\\[sensors\\]", "[[fault]]\ntype = \"damper-stuck\"\ncorner = \"fm\"\nat = \"c_max\"\n[sensors]",
       "fault[0].corner: must be \"fl\""},
      {"\\[sensors\\]", "[[fault]]\ntype = \"sensor-dropout\"\nsensor = 9\n[sensors]",
       "fault[0].sensor: must be 0 to 7"},
      {"\\[sensors\\]", "[[fault]]\ntype = \"sensor-stuck\"\nstart = 3.0\nend = 2.0\n[sensors]",
       "fault[0].end: must be after start"},
      {"\\[sensors\\]", "[[fault]]\ntype = \"payload\"\nmass_change = 0.3\nstart = 1.0\n[sensors]",
       "fault[0].start: a payload is the plant's car for the whole run"},
      {"\\[sensors\\]", "[[fault]]\ntype = \"delay\"\nperiods = 2\n[sensors]",
       "fault[0].periods: unknown key"},
      // The look-ahead sensor's profile.
      {"\\[sensors\\]", "[preview]\ndistance = 10.0\nresampling = \"cubic\"\n[sensors]",
       "preview.resampling: must be \"mean\""},
      {"\\[sensors\\]", "[preview]\ndistance = 10.0\nspacing = 1e-6\n[sensors]",
       "preview.spacing: must lie in [0.001, 1] m"},
  };
  for (const Case& c : cases) {
    const std::string message = load_error(c.pattern, c.replacement);
    EXPECT_THAT(message, HasSubstr("semiactive_bad_scenario.toml")) << c.expected;
    EXPECT_THAT(message, HasSubstr(c.expected)) << message;
  }
}

TEST(Scenario, RefusesPhysicallyMeaninglessValuesNamingTheRightKey) {
  const std::filesystem::path csv = io::data_directory() / "roads" / "example_road.csv";
  struct Case {
    std::string pattern, replacement, expected;
  };
  const Case cases[] = {
      // Issue 25: W_k 0.0 at a million km/h; a period of 31 years; a plant step that exhausts the memory.
      {"speed_kmh = 72.0", "speed_kmh = 1e6", "scenario.speed_kmh: must be at most 400 km/h"},
      {"ts = 0.005", "ts = 1e9", "control.ts: must lie in [0.0001, 0.1] s"},
      {"step = 0.001", "step = 1e-8", "plant.step: 1e-08 s gives 7e+08 plant steps"},
      // A CSV road a long way off blamed the CSV file's line 3 (its distances rounded together).
      {"type = \"bump\"\nstart = 20.0 .*\nlength = 5.0 .*\nheight = 0.05 .*\ntracks = \"both\"",
       "type = \"csv\"\nfile = \"" + csv.string() + "\"\nstart = -1e308\n",
       "road[0].start: must be a finite distance within +-1000000 m"},
      {"start = 20.0", "start = 1e300", "road[0].start: must be a finite distance"},
      // Two payloads compound: each within its limit, together not.
      {"\\[sensors\\]",
       "[[fault]]\ntype = \"payload\"\nmass_change = 0.4\n[[fault]]\ntype = \"payload\"\nmass_change = 0.4\n"
       "[sensors]",
       "fault[1].mass_change: with the payloads before it the sprung mass changes by 96 %"},
      {"\\[sensors\\]",
       "[[fault]]\ntype = \"payload\"\ncog_shift = 0.3\n[[fault]]\ntype = \"payload\"\ncog_shift = 0.3\n"
       "[sensors]",
       "fault[1].cog_shift: with the payloads before it the CoG moves by 0.6 m"},
  };
  for (const Case& c : cases) {
    const std::string message = load_error(c.pattern, c.replacement);
    EXPECT_THAT(message, HasSubstr("semiactive_bad_scenario.toml")) << c.expected;
    EXPECT_THAT(message, HasSubstr(c.expected)) << message;
  }
}

TEST(Scenario, AValveSlowerThanTheControlPeriodAllowsIsNamedInTheVehicleFile) {
  const auto folder = std::filesystem::temp_directory_path() / "semiactive_slow_valve";
  std::filesystem::create_directories(folder);
  const std::string sedan = text_of(io::data_directory() / "vehicles" / "sedan.toml");
  const std::string slides = text_of(scenario_path("slides-bumps.toml"));
  for (const auto& [tau, ts, expected] :
       {std::tuple{"1e9", "0.005", "damper.time_constant: 1e+09 s is slower than any semi-active valve"},
        std::tuple{"0.15", "0.001", "damper.time_constant: 0.15 s is more than 100 control periods"}}) {
    const std::filesystem::path vehicle = folder / "slow.toml", scenario = folder / "slow-valve.toml";
    std::ofstream(vehicle) << std::regex_replace(sedan, std::regex("time_constant = 0\\.01"),
                                                 std::string("time_constant = ") + tau);
    std::string text =
        std::regex_replace(slides, std::regex("\\.\\./vehicles/sedan\\.toml"), vehicle.string());
    text = std::regex_replace(text, std::regex("ts = 0\\.005"), std::string("ts = ") + ts);
    std::ofstream(scenario) << text;
    try {
      load_scenario(scenario);
      ADD_FAILURE() << "time_constant = " << tau << " accepted";
    } catch (const std::exception& e) {
      EXPECT_THAT(e.what(), HasSubstr("slow.toml")) << e.what();
      EXPECT_THAT(e.what(), HasSubstr(expected)) << e.what();
    }
  }
}

TEST(Scenario, DirectoriesAndDevicesAreNotReadAsEmptyFiles) {
  for (const std::filesystem::path& p :
       {std::filesystem::temp_directory_path(), std::filesystem::path("/dev/null")}) {
    try {
      load_scenario(p);
      FAIL() << p;
    } catch (const std::exception& e) {
      EXPECT_THAT(std::string(e.what()), HasSubstr("not a regular file")) << e.what();
    }
  }
  const std::string message = load_error("vehicle = \"[^\"]*\"", "vehicle = \"/dev/null\"");
  EXPECT_THAT(message, HasSubstr("scenario.vehicle: /dev/null: not a regular file")) << message;
}

TEST(Scenario, SwitchesThePlantsNonlinearities) {
  EXPECT_TRUE(load_scenario(scenario_path("slides-bumps.toml")).plant.tyre_contact);
  EXPECT_TRUE(load_scenario(scenario_path("slides-bumps.toml")).plant.bump_stops);
  const auto file = std::filesystem::temp_directory_path() / "semiactive_linear_plant.toml";
  std::ofstream(file) << std::regex_replace(
      std::regex_replace(text_of(scenario_path("slides-bumps.toml")), std::regex("damper = \"ideal\""),
                         "damper = \"ideal\"\ntyre_contact = false\nbump_stops = false"),
      std::regex("\\.\\./vehicles/sedan\\.toml"),
      (io::data_directory() / "vehicles" / "sedan.toml").string());
  const Scenario s = load_scenario(file);
  EXPECT_FALSE(s.plant.tyre_contact);
  EXPECT_FALSE(s.plant.bump_stops);
}

/// The slides' scenario with the gain observer on a gain file, ts and vehicle as given.
Scenario gain_scenario(const std::string& gain, double ts = 0.005, const std::string& vehicle_change = "") {
  const auto folder = std::filesystem::temp_directory_path();
  std::string car = text_of(io::data_directory() / "vehicles" / "sedan.toml");
  if (!vehicle_change.empty())
    car = std::regex_replace(car, std::regex("spring_stiffness = 19960.0"), vehicle_change);
  std::ofstream(folder / "semiactive_gain_vehicle.toml") << car;
  std::string text = text_of(scenario_path("slides-bumps.toml"));
  text = std::regex_replace(text, std::regex("\\.\\./vehicles/sedan\\.toml"), "semiactive_gain_vehicle.toml");
  text = std::regex_replace(text, std::regex("estimation = \"true-state\""),
                            "estimation = \"observer\"\nobserver_gain = \"" +
                                (io::data_directory() / "observers" / gain).string() + "\"");
  text = std::regex_replace(text, std::regex("ts = 0.005 "), "ts = " + std::to_string(ts) + " ");
  const auto file = folder / "semiactive_gain_scenario.toml";
  std::ofstream(file) << text;
  return load_scenario(file);
}

std::string gain_error(const Scenario& s) {
  try {
    scenario_observer_gain(s, model::FullCarModel(s.vehicle));
  } catch (const std::exception& e) {
    return e.what();
  }
  return "no error";
}

TEST(Scenario, AGainFileMustMatchTheVehicleMeasurementsAndSamplingPeriod) {
  EXPECT_EQ(gain_error(gain_scenario("sedan_slides_lambda1.json")), "no error");
  EXPECT_THAT(gain_error(gain_scenario("sedan_production_lambda098.json")),
              HasSubstr("control.observer_gain: " + (io::data_directory() / "observers").string() +
                        "/sedan_production_lambda098.json: designed for measurements 'production'"));
  EXPECT_THAT(gain_error(gain_scenario("sedan_slides_lambda1.json", 0.01)),
              HasSubstr("designed for Ts = 0.005 s, the scenario has control.ts = 0.01 s"));
  // Same name, a 20 % softer front spring: another car for the observer.
  EXPECT_THAT(gain_error(gain_scenario("sedan_slides_lambda1.json", 0.005, "spring_stiffness = 16000.0")),
              HasSubstr("designed for other parameters of vehicle 'sedan'"));
}

TEST(Scenario, ReadsTheKalmanObserverAndItsNoiseSettings) {
  const auto file = std::filesystem::temp_directory_path() / "semiactive_kalman_scenario.toml";
  std::string text = std::regex_replace(text_of(scenario_path("slides-bumps.toml")),
                                        std::regex("estimation = \"true-state\""),
                                        "estimation = \"observer\"\nobserver = \"kalman\"\n"
                                        "kalman_road_noise = 2e-3\nkalman_state_noise = 0.0");
  text = std::regex_replace(text, std::regex("acceleration_noise = 0.0 "), "acceleration_noise = 0.1 ");
  std::ofstream(file) << std::regex_replace(text, std::regex("\\.\\./vehicles/sedan\\.toml"),
                                            (io::data_directory() / "vehicles" / "sedan.toml").string());
  const Scenario s = load_scenario(file);
  EXPECT_EQ(s.estimation, Estimation::observer);
  EXPECT_EQ(s.observer, ObserverKind::kalman);
  // The filter's noise: the file's process noise, the sensors' noise where they have some, the design's
  // defaults where they are ideal (position_noise = 0 here), the scenario's road model.
  const observer::KalmanSettings k = scenario_kalman_settings(s);
  EXPECT_DOUBLE_EQ(k.road_noise, 2e-3);
  EXPECT_DOUBLE_EQ(k.state_noise, 0.0);
  EXPECT_DOUBLE_EQ(k.noise_accel, 0.1);
  EXPECT_DOUBLE_EQ(k.noise_position, observer::DesignSettings{}.noise_position);
  EXPECT_DOUBLE_EQ(k.lambda, 1.0);
  // A caller that would build the gain observer for it is stopped, not silently given another estimator.
  const model::FullCarModel car(s.vehicle);
  EXPECT_THROW(scenario_observer_gain(s, car), std::invalid_argument);
  EXPECT_NE(dynamic_cast<observer::KalmanEstimator*>(make_state_estimator(s, car).get()), nullptr);
  // The Kalman filter is the default; a gain file means the gain observer.
  EXPECT_EQ(load_scenario(scenario_path("slides-bumps.toml")).observer, ObserverKind::kalman);
  const std::string with_gain_text = std::regex_replace(
      text_of(file), std::regex("observer = \"kalman\"\n.*\n.*\n"), "observer_gain = \"gain.json\"\n");
  std::ofstream(file) << with_gain_text;
  const Scenario with_gain = load_scenario(file);
  EXPECT_EQ(with_gain.observer, ObserverKind::gain);
  EXPECT_EQ(with_gain.observer_gain, file.parent_path() / "gain.json");
}

TEST(Scenario, BadVehicleIsNamedThroughTheScenario) {
  const std::string message = load_error("vehicle = \"[^\"]*\"", "vehicle = \"no/such/car.toml\"");
  EXPECT_THAT(message, HasSubstr("scenario.vehicle"));
  EXPECT_THAT(message, HasSubstr("file not found"));
}

}  // namespace
}  // namespace semiactive::sim
