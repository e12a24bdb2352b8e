#pragma once
/// Controllers use the vehicle's damping bounds (model/damping_bounds.hpp) under their own name.
#include "semiactive/model/damping_bounds.hpp"

namespace semiactive::control {
using model::DampingBounds;
}  // namespace semiactive::control
