#pragma once
/// The seed of the forward sensitivities of one control period of the car with its valve, in the period's
/// variables [x (14); s (4); u (4)] (the limit's plant and the nonlinear MPC's prediction): G = dx/d[.],
/// S = ds/d[.] (the valve's state) and T = d sigma(u)/d[.] (the valve state the command asks for).
#include "semiactive/model/full_car_model.hpp"

namespace semiactive::model {

/// `slope`: d sigma / du of each corner. Without lag (`lag` false) the valve state is sigma(u) from the
/// start, so S = T.
template <class CarTangent, class ValveTangent>
void seed_period_tangents(const CornerVector& slope, bool lag, CarTangent& G, ValveTangent& S,
                          ValveTangent& T) noexcept {
  static_assert(CarTangent::ColsAtCompileTime == kStates + 2 * kCorners);
  G.setZero();
  G.template leftCols<kStates>().setIdentity();
  T.setZero();
  T.template rightCols<kCorners>() = slope.asDiagonal();
  if (lag) {
    S.setZero();
    S.template middleCols<kCorners>(kStates).setIdentity();
  } else {
    S = T;
  }
}

}  // namespace semiactive::model
