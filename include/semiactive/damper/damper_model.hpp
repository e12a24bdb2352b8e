#pragma once
/// The semi-active dampers of the plant (the "true" car), four of them, commanded in damping.
///
/// Whatever the controller commands, a damper model only dissipates: its force F on the wheel side
/// (the body feels -F) always satisfies F * z_def_dot >= 0.
#include "semiactive/model/full_car_model.hpp"

namespace semiactive::damper {

class DamperModel {
 public:
  virtual ~DamperModel() = default;
  /// Back to the nominal damping, no lag pending.
  virtual void reset() noexcept = 0;
  /// A new damping command per corner [N s/m]; it is clamped to [c_min, c_max], NaN means nominal.
  /// Returns the number of corners whose command lay outside the bounds (or was not finite).
  virtual int command(const model::CornerVector& damping) noexcept = 0;
  /// Advances the damper's own dynamics (the lag of its valve) by dt [s].
  virtual void advance(double dt) noexcept = 0;
  /// Damper forces [N] at the given deflections [m] and deflection rates [m/s].
  virtual model::CornerVector force(const model::CornerVector& deflection,
                                    const model::CornerVector& deflection_rate) const noexcept = 0;
  /// The damping in force now [N s/m] (for the ER damper: its equivalent linear damping).
  virtual model::CornerVector damping() const noexcept = 0;
};

}  // namespace semiactive::damper
