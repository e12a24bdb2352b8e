#pragma once
/// The damper a law predicts: how its valve follows the command and what force a damping gives
/// (key `damper_model` of the MPC laws, default the plant's).
///
/// A continuously variable, ER or MR damper follows its command through a first-order lag,
/// c_dot = (c_cmd - c) / tau: over one period c[k+1] = a c[k] + (1 - a) c_cmd[k], a = exp(-Ts / tau). At
/// Ts = 5 ms a 10 ms valve is two periods late, and a prediction that takes the commanded damping from the
/// start of the period is wrong by that much. The force law is the ideal damper's F = c z_def_dot or the
/// ER damper's (model/er_damper_law.hpp), whose damping c maps to a duty cycle.
///
/// For the LPV prediction the force is written F = c_lin z_def_dot + (c - c_lin) phi: a part linear in the
/// state with the damping c_lin (c_nom for the ideal damper, the ER damper's own viscous c0), and the
/// command's authority phi, the force per unit damping at the current deflection and rate, frozen over the
/// horizon: phi = z_def_dot for the ideal damper, f_c tanh(c1 z_def_dot + k1 z_def) / (f_c tanh(c1 v_ref) /
/// v_ref) for the ER damper (0 where it would push). The ER damper's k0 z_def is a spring of the car.
#include <string_view>

#include "semiactive/model/damping_bounds.hpp"
#include "semiactive/model/er_damper_law.hpp"
#include "semiactive/model/vehicle_parameters.hpp"

namespace semiactive::control {

/// The force law of a predicted damper.
enum class DamperForceLaw { linear, er };

struct DamperPrediction {
  /// First-order lag of the damping on its command [s]; 0: the damping is the command from the start
  /// of the period (the slides' assumption).
  double time_constant = 0.0;
  DamperForceLaw law = DamperForceLaw::linear;
  model::ErDamperLaw er;  ///< the ER damper's coefficients (law == er)

  /// The damping of the part linear in the state, per corner [N s/m].
  model::CornerVector linear_damping(const model::DampingBounds& bounds) const noexcept;
  /// The spring the force law adds in parallel to each suspension spring [N/m] (the ER damper's k0).
  double added_stiffness() const noexcept { return law == DamperForceLaw::er ? er.k0 : 0.0; }
  /// phi of one corner at deflection z [m] and rate v [m/s]: the force per unit damping [m/s].
  double authority(double z, double v) const noexcept { return authority(z, v, er.gain_at_reference()); }
  /// The same with the ER law's gain at its reference rate given (er.gain_at_reference(), computed once by
  /// a caller that schedules many corners and periods).
  double authority(double z, double v, double gain_at_reference) const noexcept;
  /// a = exp(-ts / tau) of the valve over one period (0 without lag).
  double valve_decay(double ts) const noexcept;
};

/// What `damper_model` names: "ideal" (F = c z_def_dot, no lag), "lagged" (the same through the vehicle's
/// valve lag, damper.time_constant), "er" (the ER damper's force law through the same lag).
/// @throws std::invalid_argument for another name.
DamperPrediction damper_prediction(std::string_view name, const model::VehicleParameters& vehicle,
                                   const model::ErDamperLaw& er);

}  // namespace semiactive::control
