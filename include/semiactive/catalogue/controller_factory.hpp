#pragma once
/// Every control law by name with its settings (a table of the scenario file; defaults when absent): the
/// real-time laws of realtime_catalogue/, the offline optimal-mpc of optimal/ (IPOPT) and `replay`
/// (replay_law.hpp).
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#include "semiactive/control/controller.hpp"
#include "semiactive/io/toml_table.hpp"
#include "semiactive/realtime_catalogue/realtime_laws.hpp"

namespace semiactive::catalogue {

/// Throws std::invalid_argument for an unknown name (listing the known ones) or a bad setting
/// (naming the file and key). `settings` may be null: every setting takes its default.
std::unique_ptr<control::Controller> make_controller(std::string_view name,
                                                     const realtime_catalogue::ControllerContext& context,
                                                     io::TomlTable* settings = nullptr);

/// The names make_controller accepts, with a one-line description each: the real-time laws, then the
/// offline ones.
std::vector<realtime_catalogue::ControllerInfo> controller_catalogue();

/// The catalogue's entry of the named law; empty for a name it does not have.
std::optional<realtime_catalogue::ControllerInfo> find_controller(std::string_view name);

}  // namespace semiactive::catalogue
