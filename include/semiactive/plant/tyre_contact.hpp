#pragma once
/// The vertical contact of one tyre with the road: a linear spring that can push but never pull.
/// In the plant's coordinates (deviation from static equilibrium, gravity balanced by the static load
/// F0), the tyre's force on the wheel beyond F0 is kt (z_r - z_us) while the tyre is on the ground and
/// -F0 once the wheel has left it (total force F0 + kt (z_r - z_us) <= 0). Its potential energy (about
/// static equilibrium, gravity's work on the static load included) keeps F = dV/d(z_r - z_us):
///   V = kt d^2 / 2                      for d = z_r - z_us >= -F0 / kt (on the ground),
///   V = F0^2 / (2 kt) - F0 (d + F0 / kt) beyond (in the air).
#include <cmath>

namespace semiactive::plant {

struct TyreContact {
  double stiffness = 0.0;    ///< kt [N/m]
  double static_load = 0.0;  ///< F0 [N], the tyre's share of the car's weight
  bool enabled = true;       ///< false: the linear tyre that also pulls

  /// Force on the wheel beyond the static load [N] at the compression d = z_r - z_us [m].
  double force(double compression) const noexcept {
    const double linear = stiffness * compression;
    return enabled ? std::fmax(linear, -static_load) : linear;
  }
  /// Total vertical force of the road on the tyre [N] (>= 0 when enabled).
  double total_force(double compression) const noexcept { return static_load + force(compression); }
  /// Potential energy [J] at the compression d [m].
  double energy(double compression) const noexcept {
    const double lift = -static_load / stiffness;  // the compression at which the wheel leaves the road
    if (!enabled || compression >= lift) return 0.5 * stiffness * compression * compression;
    return 0.5 * stiffness * lift * lift - static_load * (compression - lift);
  }
};

}  // namespace semiactive::plant
