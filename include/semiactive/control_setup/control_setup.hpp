#pragma once
/// What a configuration file says about the controller side of the car, read by one strict reader for
/// the simulator's scenario files (sim::parse_scenario) and for the ECU's settings text (semiactive.h):
///
///   [control]   ts (s, 0.005), measurements ("slides" | "production"),
///               estimation ("true-state" | "observer"),
///               observer ("kalman" | "gain"; default "kalman", or "gain" when observer_gain is given): the
///               time-varying Kalman filter with kalman_road_noise (m per step), kalman_state_noise (-) and
///               kalman_force_noise (N) (kalman_settings.hpp), or the extended H2 observer with a fixed or
///               scheduled LMI gain,
///               observer_gain (path, optional with observer = "gain": designed at start-up when absent)
///   [observer]  lambda (default: 1 for slides, 0.98 for production measurements), mu, radius,
///               method ("lmi" | "riccati"): the design at start-up when no gain file is given
///   [sensors]   acceleration_noise (m/s^2), position_noise (m): the sensors' noise, which the estimator
///               assumes (a simulator reads its other keys, ControlSetupReading::other_sensor_keys)
///   [controllers.<name>]  that law's settings, read by the law when it is built
/// Errors name the file, the key and the reason.
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "semiactive/io/toml_table.hpp"
#include "semiactive/model/er_damper_law.hpp"
#include "semiactive/model/full_car_model.hpp"
#include "semiactive/observer/design_settings.hpp"
#include "semiactive/observer/kalman_settings.hpp"

namespace semiactive::control_setup {

/// What the law is told: the true state (a simulator's yardstick) or an estimate from the measurements.
enum class Estimation { true_state, observer };
/// With Estimation::observer: the extended observer with a fixed or scheduled gain (designed offline or
/// at start-up), or the time-varying Kalman filter whose gain follows the applied damping.
enum class ObserverKind { gain, kalman };

/// The controller side of a configuration: control period, sensors, estimator and the laws' settings.
struct ControlSetup {
  std::filesystem::path file;          ///< where it was read from, named in errors
  std::filesystem::path vehicle_file;  ///< the car's file, named in errors about a gain file
  double ts = 0.005;                   ///< control period [s]
  model::MeasurementSet measurements = model::MeasurementSet::slides;
  /// The sensors' noise (standard deviations) [m/s^2] and [m]; 0 for ideal sensors, when the estimator
  /// assumes the design's default levels.
  double acceleration_noise = 0.0;
  double position_noise = 0.0;
  Estimation estimation = Estimation::true_state;
  ObserverKind observer = ObserverKind::kalman;
  std::filesystem::path observer_gain;       ///< empty: design at start-up
  observer::DesignSettings observer_design;  ///< [observer]: lambda, mu, radius, method
  /// observer = "kalman": road_noise, state_noise and force_noise from [control] (the road model and the
  /// sensor noise come from the rest of the setup: kalman_settings()).
  observer::KalmanSettings kalman;
  /// Key `kalman_force_law`: "plant" (default; the filter models the force law of the dampers the car has,
  /// er_damper below, KalmanSettings::er_damper) or "linear" (F = c v).
  bool kalman_plant_force_law = true;
  /// The car's dampers when they are ER dampers: [control.er_damper] c0, k0, fc, c1, k1, reference_rate
  /// (an ECU's settings, the C interface's text; a scenario takes its plant's, [plant] damper = "er").
  /// The Kalman filter and a law's damper_model "plant" model them. None: dampers of the linear law.
  std::optional<model::ErDamperLaw> er_damper = std::nullopt;
  /// The parsed file, for the laws' own [controllers.<name>] tables (null: every law takes its defaults).
  std::shared_ptr<const toml::table> document;

  /// The [controllers.<name>] table if the setup has one (strict reader), else nullopt.
  std::optional<io::TomlTable> controller_settings(std::string_view controller) const;
};

/// The coefficients of an ER damper's force law from `table` (c0, k0, fc, c1, k1, reference_rate over
/// `defaults`), each checked (finite; c0, k0 >= 0; fc, c1, reference_rate > 0; k1 any), an error naming the
/// table's file and key.
model::ErDamperLaw read_er_damper_law(io::TomlTable& table, const model::ErDamperLaw& defaults = {});

/// The [controllers.<name>] table of `document` (read from `file`) if it has one, else nullopt.
std::optional<io::TomlTable> controller_settings(const std::shared_ptr<const toml::table>& document,
                                                 const std::filesystem::path& file,
                                                 std::string_view controller);

/// How a reader of a whole file asks for its controller side.
struct ControlSetupReading {
  /// The names a [controllers.<name>] table may have (a misspelt table would otherwise be ignored and the
  /// law run with its defaults).
  std::vector<std::string> laws;
  /// control.estimation when the file does not say.
  Estimation estimation = Estimation::true_state;
  /// Reads the other keys of [sensors] (a simulator's bias and seed); empty: they are errors.
  std::function<void(io::TomlTable& sensors)> other_sensor_keys;
};

/// Reads [control], [observer], [sensors] and checks the names of the [controllers] tables of `root`
/// (a view of `document`, read from root.file(); relative paths start from its folder). The caller reads
/// the file's other keys and finishes `root`. Throws std::invalid_argument "file: key: reason".
ControlSetup read_control_setup(io::TomlTable& root, std::shared_ptr<const toml::table> document,
                                const ControlSetupReading& reading);

}  // namespace semiactive::control_setup
