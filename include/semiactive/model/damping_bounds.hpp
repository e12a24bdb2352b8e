#pragma once
/// The admissible damping of the four dampers and the projection of any command onto it.
#include <cmath>

#include "semiactive/model/full_car_model.hpp"

namespace semiactive::model {

struct DampingBounds {
  double c_min = 0.0;                           ///< [N s/m]
  double c_max = 0.0;                           ///< [N s/m]
  CornerVector nominal = CornerVector::Zero();  ///< passive damping per corner [N s/m]

  static DampingBounds of(const VehicleParameters& p) {
    const CornerValues c = p.nominal_damping();
    return {p.damper.c_min, p.damper.c_max, CornerVector(c[0], c[1], c[2], c[3])};
  }

  /// Clamps each corner to [c_min, c_max]; a non-finite value becomes the nominal damping.
  /// Returns true when every value was finite.
  bool clamp(CornerVector& c) const noexcept {
    bool finite = true;
    for (int i = 0; i < kCorners; ++i) {
      if (!std::isfinite(c(i))) {
        c(i) = nominal(i);
        finite = false;
      }
      c(i) = std::fmin(std::fmax(c(i), c_min), c_max);
    }
    return finite;
  }
};

}  // namespace semiactive::model
