#pragma once
/// The MPC laws' settings read from a controller's TOML table (keys and meaning in
/// control/mpc_settings.hpp), each value validated, a bad one reported with the file and the key.
#include <string_view>

#include "semiactive/control/mpc_settings.hpp"
#include "semiactive/io/qp_dump_settings.hpp"
#include "semiactive/io/toml_table.hpp"
#include "semiactive/model/vehicle_parameters.hpp"

namespace semiactive::io {

/// Reads the cost keys from `table` (null: the preset's values), validating each (file + key in the
/// message): the preset of key `tuning` (default `default_preset`, the law's own), then every explicit key
/// over it.
control::MpcCostSettings read_mpc_cost_settings(TomlTable* table, const model::VehicleParameters& vehicle,
                                                std::string_view default_preset);
/// Which barrier weight a law's solver takes: the condensed solver's `kappa`, FMPC's `stagewise_kappa`, or
/// both (a law that runs neither barrier method in real time, or both).
enum class BarrierWeightKeys { condensed, stagewise, both };

/// Keys `kappa` and/or `stagewise_kappa` (as `barrier`), `newton_steps`, `gap_fraction`, `tolerance`,
/// `step_limit` over `defaults` (null table: the defaults). A key of the other barrier weight is not read
/// (the caller refuses it).
control::MpcSolverSettings read_mpc_solver_settings(TomlTable* table,
                                                    BarrierWeightKeys barrier = BarrierWeightKeys::both,
                                                    const control::MpcSolverSettings& defaults = {});
/// Keys `dump_steps`, `dump_dir` (null table: no dump).
QpDumpSettings read_qp_dump_settings(TomlTable* table);

}  // namespace semiactive::io
