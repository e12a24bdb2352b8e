#pragma once
/// Builds a control law by name with its settings (a table of the scenario file; defaults when absent).
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "semiactive/control/controller.hpp"
#include "semiactive/io/toml_table.hpp"
#include "semiactive/model/discretisation.hpp"

namespace semiactive::control {

/// What a law may use at set-up: the car, its discrete model at the control period, the measurement set.
struct ControllerContext {
  const model::FullCarModel* car = nullptr;
  const model::DiscreteModel* discrete = nullptr;  ///< at Ts, with the scenario's measurement set
};

/// Throws std::invalid_argument for an unknown name (listing the known ones) or a bad setting
/// (naming the file and key). `settings` may be null: every setting takes its default.
std::unique_ptr<Controller> make_controller(std::string_view name, const ControllerContext& context,
                                            io::TomlTable* settings = nullptr);

/// The names make_controller accepts, with a one-line description each.
struct ControllerInfo {
  std::string name;
  std::string description;
};
std::vector<ControllerInfo> controller_catalogue();

}  // namespace semiactive::control
