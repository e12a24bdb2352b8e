#pragma once
/// Per-corner signals the classic semi-active laws switch on, read from the state estimate and the
/// measurement: body velocity, wheel velocity, deflection rate and body acceleration at each corner.
#include "semiactive/control/controller.hpp"

namespace semiactive::control {

struct CornerSignals {
  model::CornerVector body_velocity;      ///< z_s_dot at the corner [m/s]
  model::CornerVector wheel_velocity;     ///< z_us_dot [m/s]
  model::CornerVector deflection_rate;    ///< z_def_dot = z_s_dot_c - z_us_dot [m/s]
  model::CornerVector body_acceleration;  ///< measured z_s_ddot at the corner [m/s^2]

  static CornerSignals from(const model::FullCarModel& car, const ControllerInput& in) noexcept {
    CornerSignals s;
    const model::StateVector& x = *in.state;
    s.body_velocity = car.corner_map() * x.segment<3>(model::state::velocity);
    s.wheel_velocity = x.segment<4>(model::state::velocity + model::state::wheel_fl);
    s.deflection_rate = s.body_velocity - s.wheel_velocity;
    // Both measurement sets start with the four corner body accelerations.
    s.body_acceleration = in.measurement->head<4>();
    return s;
  }
};

}  // namespace semiactive::control
