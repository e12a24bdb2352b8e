#pragma once
/// Settings shared by the MPC laws (lpv-mpc, lpv-mpc-exact, clipped-mpc, optimal-mpc): the horizon and
/// the cost of docs/mpc.md,
///
///   J = sum_{j=1..N} [ xi1 (zs_dd_j / zs_dd_max)^2 + xi2 (theta_j / theta_max)^2 + xi3 (z_s_j / z_s_max)^2
///                    + xi4 (phi_j / phi_max)^2 + xi5 sum_c (z_def_c,j / z_def_max)^2 ]
///     + sum_{j=0..N-1} qu sum_c (delta_c_c,j / (c_max - c_min))^2,
///
/// where (zs_dd_j / zs_dd_max)^2 is the comfort term of period j-1 -> j (it uses the input u_{j-1}, the
/// current one included): the mean square of the heave acceleration over the period ("integrated", the
/// default) or its value at the period's start ("sampled"); see mpc_prediction_model.hpp. Qu of the
/// slides is qu / (c_max - c_min)^2 times the identity [1 / (N s/m)^2].
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "semiactive/model/vehicle_parameters.hpp"

namespace semiactive::control {

/// The comfort term of a period: the mean square of the continuous heave acceleration over it, or the
/// acceleration at one instant.
enum class AccelerationCost { integrated, sampled };

/// What the comfort term weights: the heave acceleration itself, or as the passengers feel it, through the
/// shaping of ISO 2631-1's W_k (model/wk_weighting.hpp), the index the metrics report.
enum class ComfortWeighting { flat, wk };

/// How the dampers' authority phi is scheduled over the horizon: frozen at its value now (the slides'), or
/// along the trajectory the last plan predicts from the state now (one pass of the real-time iteration).
enum class MpcScheduling { frozen, predicted };

/// The longest control period the W_k-weighted cost is made for [s]: its filter's corners lie at 2.4 to
/// 12.5 Hz, and a longer period would hold the damper over a large part of their cycles.
inline constexpr double kMaxWkPeriod = 0.01;

/// The longest horizon a controller table may ask for [periods].
inline constexpr int kMaxHorizon = 200;

/// The cost of an MPC law. Made only by a named preset (tuning_preset), so that no law runs a tuning
/// nobody named: the initialisers below are the slides' tuning, the base every preset starts from.
struct MpcCostSettings {
  int horizon = 10;  ///< Np [periods], key `horizon`, 1..kMaxHorizon
  /// Distinct moves over the horizon (input blocking, mpc_prediction_model.hpp), key `input_blocks`;
  /// 0: one per period (Nc = Np, the slides).
  int input_blocks = 0;
  AccelerationCost acceleration_cost = AccelerationCost::integrated;  ///< key `acceleration_cost`
  ComfortWeighting comfort_weighting = ComfortWeighting::flat;        ///< key `comfort_weighting`
  MpcScheduling scheduling = MpcScheduling::frozen;                   ///< key `scheduling`
  double heave_acceleration_weight = 1.0;  ///< xi1, key `heave_acceleration_weight`
  double roll_weight = 1.0;                ///< xi2, key `roll_weight`
  double heave_weight = 0.1;               ///< xi3, key `heave_weight`
  double pitch_weight = 0.0;               ///< xi4 (optional term), key `pitch_weight`
  double travel_weight = 0.0;              ///< xi5 (optional term), key `travel_weight`
  /// xi6 (optional road-holding term), key `tyre_load_weight`: sum over the corners of the mean square
  /// over the period of the dynamic tyre load kt (z_r - z_us) over the static load (integrated or sampled
  /// as the comfort term).
  double tyre_load_weight = 0.0;
  double heave_acceleration_max = 2.0;  ///< zs_dd_max [m/s^2], key `heave_acceleration_max`
  double roll_max = 0.01;               ///< theta_max [rad], key `roll_max`
  double heave_max = 0.02;              ///< z_s_max [m], key `heave_max`
  double pitch_max = 0.01;              ///< phi_max [rad], key `pitch_max`
  double travel_max = 0.08;             ///< z_def_max [m], key `travel_max` (default: damper.travel_limit)
  double input_weight = 1e-3;           ///< qu [-], key `input_weight`; > 0 (keeps R > 0 at rho = 0)
  /// The damping the input weight pulls each command towards, and the QP's origin, as a fraction of
  /// [c_min, c_max] in (0, 1), key `reference_damping`; < 0: the vehicle's nominal (passive) damping. A
  /// law held near a firm reference keeps the wheels on a road it cannot see coming: the expected tyre load
  /// of the unseen road falls as the damping rises, which a prediction with the road held does not know.
  double reference_damping = -1.0;
  double max_deflection_rate = 3.0;  ///< |rho| is saturated here [m/s], key `max_deflection_rate`

 private:
  MpcCostSettings() = default;
  friend MpcCostSettings tuning_preset(std::string_view name, const model::VehicleParameters& vehicle);
};

/// The tuning lpv-mpc, lpv-mpc-exact and clipped-mpc have by name: they solve the same QP.
inline constexpr std::string_view kRealtimeMpcTuning = "balanced";

/// Real-time and accurate solver settings of lpv-mpc / lpv-mpc-exact. Each field means one thing
/// whatever the formulation: the condensed solver and FMPC scale their barrier weights differently,
/// so each has its own.
struct MpcSolverSettings {
  /// Barrier weight of the condensed real-time solver (formulation "condensed", the default), relative
  /// to the mean diagonal of its scaled Hessian [-] (CondensedBarrierSettings::relative_kappa), key `kappa`
  /// (the files' name, kept). With up to 10 Newton steps it comes closer to the exact optimum than a larger
  /// weight with fewer steps (docs/mpc.md, "Real-time accuracy").
  double relative_kappa = 1e-4;
  /// Barrier weight of FMPC's real-time mode (formulation "stagewise"), in FMPC's scaled objective
  /// units (FmpcSettings::kappa), key `stagewise_kappa`.
  double stagewise_kappa = 1e-4;
  /// Newton steps per period in real-time mode (both formulations), key `newton_steps`.
  int newton_steps = 10;
  /// The condensed real-time solver stops early once the Newton decrement is below this fraction of
  /// the barrier's duality gap (see CondensedBarrierSettings), key `gap_fraction`; 0: always
  /// `newton_steps` unless converged to rounding level.
  double gap_fraction = 1e-2;
  double tolerance = 1e-8;  ///< lpv-mpc-exact: FMPC accurate mode's tolerance (scaled), key `tolerance`
  /// Trust region of the plan, key `step_limit`, in (0, 1]: each move of a solve lies within step_limit
  /// (c_max - c_min) of the same move of the last plan shifted by a period (of nominal damping after a
  /// cold start), as nmpc's. The plan then moves a bounded amount a period, so the estimate's noise does
  /// not toss the commands from one bound to the other; 1: no limit inside the damping range. lpv-mpc's
  /// default depends on its preview (default_step_limit(), lpv_mpc.hpp).
  double step_limit = 1.0;
};

/// The cost of a tuning preset: "slides" (the source study: horizon 10, no blocking, the weights above),
/// "comfort", "balanced", "handling", "grip", "firm" (docs/mpc.md, "Presets"). travel_max is the vehicle's
/// travel limit.
/// @throws std::invalid_argument for an unknown name.
MpcCostSettings tuning_preset(std::string_view name, const model::VehicleParameters& vehicle);

/// Throws std::invalid_argument naming the field when a value is out of its range.
void validate(const MpcCostSettings& s);

}  // namespace semiactive::control
