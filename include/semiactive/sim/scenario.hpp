#pragma once
/// A simulation scenario (TOML, data/scenarios/*.toml): the car, the speed and duration, the road,
/// the plant, the sensors, the estimation and the controllers' settings. Layout:
///
///   [scenario]  name, description, vehicle (path, relative to the scenario file), speed_kmh, duration (s),
///               start_distance (m, default 0)
///   [control], [observer], the noise of [sensors], [controllers.<name>]: the controller side, read by
///               control_setup::read_control_setup (control_setup.hpp)
///   [plant]     step (s, 0.001), damper ("ideal" | "er"), tyre_contact (true: wheels can leave the road),
///               bump_stops (true: elastic stops beyond the travel limit), log ("control": a CSV row per
///               control period, the default; "plant": a row per plant step), [plant.er_damper] c0, k0, fc,
///               c1, k1, reference_rate
///   [sensors]   acceleration_bias, position_bias, seed (besides the noise)
///   [preview]   distance (m), noise (m), delay (s), spacing (m), seed: a look-ahead road sensor
///               (road_preview_sensor.hpp), for the laws that preview the road
///   [[road]]    type = "bump" (start, length, height, tracks = "both" | "left" | "right"),
///               "iso" (class, start, length, seed, spacing, min_frequency, max_frequency, fade_in,
///               fade_out), "csv" (file, start), "crg" (an OpenCRG surface: file; start, the u of the
///               reference line where the front axle starts, default the first u plus the wheelbase;
///               lateral_offset, the v of the car's centre line, default 0; past_end = "error" | "hold" |
///               "repeat", default "error": a run that would drive beyond the line's ends or put a wheel
///               beyond its border is refused here, naming the key)
///   [[fault]]   type, start, end (s) and the fault's own keys (fault.hpp)
/// Unknown keys, wrong types and bad values are errors naming the file, the key and the reason; so are a
/// name that is not a plain folder name, a [controllers.<name>] table of no known law, and a run longer
/// than the stated limits (kMaxDurationS, kMaxControlSteps, kMaxPlantSteps), all refused before anything
/// is allocated for the run.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "semiactive/control_setup/control_setup.hpp"
#include "semiactive/damper/er_damper.hpp"
#include "semiactive/io/toml_table.hpp"
#include "semiactive/model/vehicle_parameters.hpp"
#include "semiactive/observer/design_settings.hpp"
#include "semiactive/observer/kalman_settings.hpp"
#include "semiactive/plant/full_car_plant.hpp"
#include "semiactive/plant/sensors.hpp"
#include "semiactive/road/road_segment.hpp"
#include "semiactive/sim/fault.hpp"
#include "semiactive/sim/road_preview_sensor.hpp"
#include "semiactive/sim/scenario_override.hpp"

namespace semiactive::sim {

enum class DamperKind { ideal, er };
/// The rows of a run's CSV log: one per control period, or one per plant integration step (the
/// metrics always read the plant-rate signals).
enum class LogRate { control, plant };
/// A scenario's estimation and observer are those of its controller side.
using control_setup::Estimation;
using control_setup::ObserverKind;

/// Limits on the size of a run, so that a typing error is an error, not an exhausted memory: the logs
/// hold about 1 kB per control step and per plant step (6 kB a period at the default rates).
inline constexpr double kMaxDurationS = 3600.0;    ///< scenario.duration [s]
inline constexpr long kMaxControlSteps = 200'000;  ///< duration / control.ts (1000 s at Ts = 5 ms)
inline constexpr double kMaxRoadStartM = 1e6;      ///< |road[i].start| [m]
inline constexpr long kMaxPlantSteps = 1'000'000;  ///< duration / plant.step (1000 s at the default 1 ms)

struct Scenario {
  std::string name;
  std::string description;
  std::filesystem::path file;  ///< where it was read from (empty if built in code)
  std::filesystem::path vehicle_file;
  model::VehicleParameters vehicle;
  double speed_mps = 20.0;        ///< constant speed [m/s]
  double duration_s = 5.0;        ///< [s]
  double start_distance_m = 0.0;  ///< front-axle distance at t = 0 [m]
  double ts = 0.005;              ///< control period [s]
  Estimation estimation = Estimation::true_state;
  std::filesystem::path observer_gain;       ///< empty: design at start-up
  observer::DesignSettings observer_design;  ///< [observer]: lambda, mu, radius, method
  ObserverKind observer = ObserverKind::kalman;
  /// observer = "kalman": road_noise, state_noise and force_noise from [control]; the road model (lambda) and
  /// the sensor noise are the scenario's (control_setup::kalman_settings).
  observer::KalmanSettings kalman;
  /// [control] kalman_force_law = "plant" (default): the filter models the plant's ER damper where it has
  /// one.
  bool kalman_plant_force_law = true;
  plant::PlantSettings plant;
  DamperKind damper = DamperKind::ideal;
  LogRate log_rate = LogRate::control;  ///< [plant] log
  damper::ErDamperSettings er_damper;
  plant::SensorSettings sensors;
  RoadPreviewSettings preview;  ///< distance 0: the car has no look-ahead road sensor
  std::vector<road::RoadSegment> road;
  std::vector<Fault> faults;  ///< [[fault]] (fault.hpp)
  /// The parsed file, for the controllers' own settings tables.
  std::shared_ptr<const toml::table> document;

  /// The [controllers.<name>] table if the scenario has one (strict reader), else nullopt.
  std::optional<io::TomlTable> controller_settings(std::string_view controller) const;
  /// The controller side as it stands now (a caller may have changed a field since the file was read).
  control_setup::ControlSetup control_setup() const;
  /// Number of control steps.
  long steps() const;
};

/// Reads and checks a scenario file, with `overrides` applied to the parsed document first (so an overridden
/// value is checked as one written in the file). Throws with "file: key: reason".
Scenario load_scenario(const std::filesystem::path& file,
                       const std::vector<ScenarioOverride>& overrides = {});
/// The same for a document parsed elsewhere (a settings text, say); `file` names it in errors and is the
/// folder relative paths start from.
Scenario parse_scenario(std::shared_ptr<const toml::table> document, const std::filesystem::path& file);

}  // namespace semiactive::sim
