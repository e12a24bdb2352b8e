#pragma once
/// Vehicle parameter files (TOML, data/vehicles/*.toml). Layout, SI units:
///   [vehicle] name, source
///   [body]    sprung_mass, roll_inertia, pitch_inertia, cog_to_front_axle, cog_to_rear_axle,
///             front_half_track, rear_half_track
///   [front], [rear]  unsprung_mass, spring_stiffness, nominal_damping, tyre_stiffness
///   [damper]  c_min, c_max, time_constant, travel_limit (also the clearance of the stops)
///   [stops]   stiffness (N/m, 1e5), progression (m, 0.01): optional, the elastic bump/rebound stops
/// Every key is required unless a default is given; unknown keys, wrong types and non-physical values are
/// errors naming the file, the key and the reason.
#include <filesystem>
#include <optional>
#include <string>

#include <toml++/toml.h>

#include "semiactive/model/vehicle_parameters.hpp"

namespace semiactive::io {

/// Throws std::invalid_argument / std::runtime_error with "file: key: reason".
model::VehicleParameters load_vehicle(const std::filesystem::path& file);
/// The same for a vehicle document parsed elsewhere (a file with changed keys, say); `file` names it in
/// errors.
model::VehicleParameters parse_vehicle(const toml::table& document, const std::string& file);

/// The project's data folder (vehicles, scenarios, observer gains, studies, sweeps): SEMIACTIVE_DATA_DIR in
/// the environment; else, for an installed program, the data installed with it (share/semiactive/data of
/// its install prefix, found from the program's own path); else the source tree's data/ (a program run
/// from its build tree).
std::filesystem::path data_directory();

/// The folder `from_program` (relative) from the running program's folder (/proc/self/exe, links resolved)
/// when it holds the folder `marker` (empty: when it exists itself): how an installed
/// program finds what was installed with it, whatever the prefix. nullopt otherwise (a program in its
/// build tree).
std::optional<std::filesystem::path> installed_beside_program(const std::filesystem::path& from_program,
                                                              const std::filesystem::path& marker = {});

}  // namespace semiactive::io
