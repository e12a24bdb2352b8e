#pragma once
/// Settings shared by the MPC laws (lpv-mpc, lpv-mpc-exact, clipped-mpc, optimal-mpc): the horizon and
/// the cost of docs/mpc.md,
///
///   J = sum_{j=1..N} [ xi1 (zs_dd_j / zs_dd_max)^2 + xi2 (theta_j / theta_max)^2 + xi3 (z_s_j / z_s_max)^2
///                    + xi4 (phi_j / phi_max)^2 + xi5 sum_c (z_def_c,j / z_def_max)^2 ]
///     + sum_{j=0..N-1} qu sum_c (delta_c_c,j / (c_max - c_min))^2,
///
/// where zs_dd_j is the heave acceleration over step j-1 -> j (it uses the input u_{j-1}, the current one
/// included). Qu of the slides is qu / (c_max - c_min)^2 times the identity [1 / (N s/m)^2].
#include <cstdint>
#include <string>
#include <vector>

#include "semiactive/io/toml_table.hpp"
#include "semiactive/model/vehicle_parameters.hpp"

namespace semiactive::control {

struct MpcCostSettings {
  int horizon = 10;                        ///< Np = Nc [steps], key `horizon`
  double heave_acceleration_weight = 1.0;  ///< xi1, key `heave_acceleration_weight`
  double roll_weight = 1.0;                ///< xi2, key `roll_weight`
  double heave_weight = 0.1;               ///< xi3, key `heave_weight`
  double pitch_weight = 0.0;               ///< xi4 (optional term), key `pitch_weight`
  double travel_weight = 0.0;              ///< xi5 (optional term), key `travel_weight`
  double heave_acceleration_max = 2.0;     ///< zs_dd_max [m/s^2], key `heave_acceleration_max`
  double roll_max = 0.01;                  ///< theta_max [rad], key `roll_max`
  double heave_max = 0.02;                 ///< z_s_max [m], key `heave_max`
  double pitch_max = 0.01;                 ///< phi_max [rad], key `pitch_max`
  double travel_max = 0.08;                ///< z_def_max [m], key `travel_max` (default: damper.travel_limit)
  double input_weight = 1e-3;              ///< qu [-], key `input_weight`; > 0 (keeps R > 0 at rho = 0)
  double max_deflection_rate = 3.0;        ///< |rho| is saturated here [m/s], key `max_deflection_rate`
};

/// Real-time and accurate solver settings of lpv-mpc / lpv-mpc-exact.
struct MpcSolverSettings {
  double kappa = 1e-3;   ///< barrier weight of the real-time mode (scaled units), key `kappa`
  int newton_steps = 5;  ///< Newton steps per period in real-time mode, key `newton_steps`
  /// Real-time mode stops early once the Newton decrement is below this fraction of the barrier's
  /// duality gap (see CondensedBarrierSettings), key `gap_fraction`; 0: always `newton_steps`
  /// unless converged to rounding level.
  double gap_fraction = 1e-2;
  double tolerance = 1e-8;  ///< accurate mode tolerance (scaled), key `tolerance`
};

/// QPs to write as ocp-qp/1 files (see lpv_mpc.hpp).
struct MpcDumpSettings {
  std::vector<std::int64_t> steps;  ///< control steps (0 = first compute() after reset), key `dump_steps`
  std::string directory = ".";      ///< key `dump_dir`
};

/// Reads the cost keys from `table` (null: defaults), validating each (file + key in the message).
/// The default travel_max is the vehicle's damper travel limit.
MpcCostSettings read_mpc_cost_settings(io::TomlTable* table, const model::VehicleParameters& vehicle);
MpcSolverSettings read_mpc_solver_settings(io::TomlTable* table);
MpcDumpSettings read_mpc_dump_settings(io::TomlTable* table);

/// Throws std::invalid_argument naming the field when a value is out of its range.
void validate(const MpcCostSettings& s);

}  // namespace semiactive::control
