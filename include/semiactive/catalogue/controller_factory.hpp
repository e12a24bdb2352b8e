#pragma once
/// Builds a control law by name with its settings (a table of the scenario file; defaults when absent):
/// the real-time laws of control/ and the offline optimal-mpc of optimal/, each table read by io/.
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "semiactive/control/controller.hpp"
#include "semiactive/io/toml_table.hpp"
#include "semiactive/model/discretisation.hpp"

namespace semiactive::catalogue {

/// What a law may use at set-up: the car, its discrete model at the control period, the measurement set.
struct ControllerContext {
  const model::FullCarModel* car = nullptr;
  const model::DiscreteModel* discrete = nullptr;  ///< at Ts, with the scenario's measurement set
  double speed_mps = 0.0;                          ///< the run's vehicle speed [m/s] (0: unknown)
  /// The look-ahead road sensor of the car: distance ahead of the front axle [m] (0: none) and the
  /// delay of its readings [s]. A law that previews the road checks that it reaches far enough.
  double preview_distance_m = 0.0;
  double preview_delay_s = 0.0;
};

/// Throws std::invalid_argument for an unknown name (listing the known ones) or a bad setting
/// (naming the file and key). `settings` may be null: every setting takes its default.
std::unique_ptr<control::Controller> make_controller(std::string_view name, const ControllerContext& context,
                                                     io::TomlTable* settings = nullptr);

/// The names make_controller accepts, with a one-line description each.
struct ControllerInfo {
  std::string name;
  std::string description;
};
std::vector<ControllerInfo> controller_catalogue();

}  // namespace semiactive::catalogue
