#pragma once
/// The real-time control laws by name with their settings (a table of a configuration file; defaults when
/// absent), each table read by io/: what an ECU can run. No offline law (optimal-mpc, IPOPT) is here:
/// catalogue::make_controller (catalogue/controller_factory.hpp) adds it one layer up.
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "semiactive/control/controller.hpp"
#include "semiactive/control/damper_prediction.hpp"
#include "semiactive/io/toml_table.hpp"
#include "semiactive/model/discretisation.hpp"

namespace semiactive::realtime_catalogue {

/// What a law may use at set-up: the car, its discrete model at the control period, the measurement set.
/// The law keeps pointers to the car and the discrete model: both must outlive it.
struct ControllerContext {
  const model::FullCarModel* car = nullptr;
  const model::DiscreteModel* discrete = nullptr;  ///< at Ts, with the configuration's measurement set
  double speed_mps = 0.0;                          ///< the vehicle speed [m/s] (0: unknown)
  /// The look-ahead road sensor of the car: how far ahead of the front axle its columns reach [m] (0: none;
  /// sim/road_preview_sensor.hpp) and the delay of its readings [s]. A law that previews the road checks
  /// that it reaches far enough.
  double preview_distance_m = 0.0;
  double preview_delay_s = 0.0;
  /// Its stated noise (standard deviation of a profile point) [m]: what a previewing law smooths for
  /// unless its table says otherwise (key `preview_noise`).
  double preview_noise_m = 0.0;
  /// The dampers the car has (a scenario's plant: valve lag and force law). Unknown (the C interface, an
  /// ECU): the vehicle's valve lag on the ideal force law. A law that predicts its damper (`damper_model`,
  /// default "plant") takes this one.
  std::optional<control::DamperPrediction> damper = std::nullopt;
};

/// A law's name with a one-line description, and what a caller running many laws must know of it.
struct ControllerInfo {
  std::string name;
  std::string description;
  /// The cost of one control period relative to a classic law's (a guide to scheduling many runs:
  /// the costliest start first).
  double relative_cost = 1.0;
  /// The law's solver need not be re-entrant (IPOPT with MUMPS): its runs, in any thread, never overlap.
  bool serialised = false;
};

/// Throws std::invalid_argument for a name that is no real-time law (listing them) or a bad setting
/// (naming the file and key). `settings` may be null: every setting takes its default; when given, every
/// key of it must be one the law reads.
std::unique_ptr<control::Controller> make_realtime_controller(std::string_view name,
                                                              const ControllerContext& context,
                                                              io::TomlTable* settings = nullptr);

/// The names make_realtime_controller accepts, in the catalogue's order.
std::vector<ControllerInfo> realtime_controller_catalogue();

}  // namespace semiactive::realtime_catalogue
