#pragma once
/// The damper's laws with their derivatives, for the models that differentiate a period of the car (the
/// clairvoyant limit's plant, the nonlinear MPC's prediction): the valve state a command asks for, and the
/// ER damper's force (er_damper_law.hpp) with its partial derivatives.
#include <cmath>

#include "semiactive/model/er_damper_law.hpp"
#include "semiactive/model/vehicle_parameters.hpp"

namespace semiactive::model {

/// A value and its derivative in the argument.
struct ValueAndSlope {
  double value = 0.0;
  double slope = 0.0;
};

/// The valve state the damping command u [N s/m] asks for: u clamped into [c_min, c_max] (a damping), or for
/// the ER damper (er not null) the duty cycle whose equivalent damping is that, clamped into [0, 1]. The box
/// is closed: a command on a bound has the slope of the inside (a step moving it inwards moves the valve).
inline ValueAndSlope valve_target(double u, double c_min, double c_max, const ErDamperLaw* er) noexcept {
  const double admissible = std::fmin(std::fmax(u, c_min), c_max);
  const bool inside = u >= c_min && u <= c_max;
  if (er == nullptr) return {admissible, inside ? 1.0 : 0.0};
  const double gain = er->gain_at_reference();
  const double d = (admissible - er->c0) / gain;
  return {std::fmin(std::fmax(d, 0.0), 1.0), inside && d >= 0.0 && d <= 1.0 ? 1.0 / gain : 0.0};
}

/// The ER damper's force at duty cycle d, deflection z [m] and rate v [m/s], and its derivatives.
struct ErForceSlopes {
  double force = 0.0;
  double d_deflection = 0.0;  ///< [N/m]
  double d_rate = 0.0;        ///< [N s/m]
  double d_duty = 0.0;        ///< [N]
};

/// Where the projection onto the dissipative set acts (the raw force would push) all are 0.
inline ErForceSlopes er_force_slopes(const ErDamperLaw& e, double d, double z, double v) noexcept {
  const double th = std::tanh(e.c1 * v + e.k1 * z);
  const double raw = e.c0 * v + e.k0 * z + e.fc * d * th;
  if (raw * v < 0.0) return {};
  const double sech2 = 1.0 - th * th;
  return {raw, e.k0 + e.fc * d * e.k1 * sech2, e.c0 + e.fc * d * e.c1 * sech2, e.fc * th};
}

/// The four dampers' forces at valve state s (damping [N s/m], or the ER damper's duty cycle when er is not
/// null), deflection z and rate v, and their derivatives in z, v and s. The linear law F = s v dissipates
/// for any s >= 0; the ER law is projected onto the dissipative set.
inline void damper_force_slopes(const ErDamperLaw* er, const CornerVector& s, const CornerVector& z,
                                const CornerVector& v, CornerVector& force, CornerVector& dz,
                                CornerVector& dv, CornerVector& ds) noexcept {
  if (er == nullptr) {
    force = s.cwiseProduct(v);
    dz.setZero();
    dv = s;
    ds = v;
    return;
  }
  for (int c = 0; c < kCorners; ++c) {
    const ErForceSlopes f = er_force_slopes(*er, s(c), z(c), v(c));
    force(c) = f.force;
    dz(c) = f.d_deflection;
    dv(c) = f.d_rate;
    ds(c) = f.d_duty;
  }
}

}  // namespace semiactive::model
