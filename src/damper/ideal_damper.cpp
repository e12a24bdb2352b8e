#include "semiactive/damper/ideal_damper.hpp"

#include <cmath>
#include <stdexcept>

namespace semiactive::damper {

int admissible_command(const model::DampingBounds& bounds, const model::CornerVector& requested,
                       model::CornerVector& admissible) noexcept {
  int outside = 0;
  for (int c = 0; c < model::kCorners; ++c) {
    const double r = requested(c);
    if (!std::isfinite(r) || r < bounds.c_min || r > bounds.c_max) ++outside;
  }
  admissible = requested;
  bounds.clamp(admissible);
  return outside;
}

IdealDamper::IdealDamper(const model::DampingBounds& bounds, double time_constant)
    : bounds_(bounds), time_constant_(time_constant) {
  if (!(std::isfinite(time_constant) && time_constant >= 0.0)) {
    throw std::invalid_argument("damper time constant must be finite and >= 0 s");
  }
  reset();
}

void IdealDamper::reset() noexcept {
  target_ = bounds_.nominal;
  damping_ = bounds_.nominal;
}

int IdealDamper::command(const model::CornerVector& damping) noexcept {
  const int outside = admissible_command(bounds_, damping, target_);
  if (time_constant_ == 0.0) damping_ = target_;
  return outside;
}

void IdealDamper::advance(double dt) noexcept {
  if (time_constant_ == 0.0) return;
  // Exact solution of the lag over dt for a constant target: stays between old value and target.
  const double blend = 1.0 - std::exp(-dt / time_constant_);
  damping_ += blend * (target_ - damping_);
}

model::CornerVector IdealDamper::force(const model::CornerVector&,
                                       const model::CornerVector& deflection_rate) const noexcept {
  return damping_.cwiseProduct(deflection_rate);
}

}  // namespace semiactive::damper
