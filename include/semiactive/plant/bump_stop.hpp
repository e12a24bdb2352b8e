#pragma once
/// The elastic bump and rebound stops of one corner: no force inside the clearance, beyond it (by a
/// penetration e = |z_def| - clearance > 0) the progressive force F = k e (1 + e / e_p), with the sign
/// of the deflection (the same sign convention as the spring force k z_def: on the wheel side, pulling
/// the body down when the suspension is extended). Purely elastic: its potential energy is
/// V = k (e^2 / 2 + e^3 / (3 e_p)), so that F = dV/dz_def.
#include <cmath>

#include "semiactive/model/vehicle_parameters.hpp"

namespace semiactive::plant {

struct BumpStop {
  double clearance = 0.0;    ///< free travel either side of static equilibrium [m]
  double stiffness = 0.0;    ///< k [N/m]
  double progression = 1.0;  ///< e_p [m]

  static BumpStop of(const model::VehicleParameters& p) {
    return {p.damper.travel_limit, p.stops.stiffness, p.stops.progression};
  }
  /// Penetration beyond the clearance [m] (0 inside it).
  double penetration(double deflection) const noexcept {
    return std::fmax(std::fabs(deflection) - clearance, 0.0);
  }
  /// Force [N] at the deflection [m].
  double force(double deflection) const noexcept {
    const double e = penetration(deflection);
    return std::copysign(stiffness * e * (1.0 + e / progression), deflection);
  }
  /// Potential energy [J] at the deflection [m].
  double energy(double deflection) const noexcept {
    const double e = penetration(deflection);
    return stiffness * e * e * (0.5 + e / (3.0 * progression));
  }
};

}  // namespace semiactive::plant
