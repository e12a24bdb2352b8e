#pragma once
/// Ideal semi-active damper: F = c z_def_dot with c the command clamped to [c_min, c_max], reached
/// through a first-order lag of time constant tau (the valve), c_dot = (c_cmd - c) / tau.
#include "semiactive/damper/damper_model.hpp"
#include "semiactive/model/damping_bounds.hpp"

namespace semiactive::damper {

class IdealDamper final : public DamperModel {
 public:
  /// tau [s] >= 0 (0: the damping follows the command at once).
  IdealDamper(const model::DampingBounds& bounds, double time_constant);
  void reset() noexcept override;
  int command(const model::CornerVector& damping) noexcept override;
  void advance(double dt) noexcept override;
  model::CornerVector force(const model::CornerVector& deflection,
                            const model::CornerVector& deflection_rate) const noexcept override;
  model::CornerVector damping() const noexcept override { return damping_; }

 private:
  model::DampingBounds bounds_;
  double time_constant_;
  model::CornerVector target_, damping_;
};

/// Clamps a damping command into bounds (NaN: nominal) and counts the corners that were outside.
int admissible_command(const model::DampingBounds& bounds, const model::CornerVector& requested,
                       model::CornerVector& admissible) noexcept;

}  // namespace semiactive::damper
