#include "semiactive/model/vehicle_parameters.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace semiactive::model {

CornerValues VehicleParameters::static_tyre_load(double gravity) const {
  const double wheelbase_m = wheelbase();
  // The sprung mass shares itself between the axles by the lever rule, then equally left/right.
  const double front_sprung = sprung_mass * gravity * lr / wheelbase_m / 2.0;
  const double rear_sprung = sprung_mass * gravity * lf / wheelbase_m / 2.0;
  const double front_load = front_sprung + front.unsprung_mass * gravity;
  const double rear_load = rear_sprung + rear.unsprung_mass * gravity;
  return {front_load, front_load, rear_load, rear_load};
}

namespace {

void require(bool condition, const std::string& origin, const std::string& field, const std::string& reason) {
  if (!condition) throw std::invalid_argument(origin + ": " + field + ": " + reason);
}

std::string number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

void require_positive(double v, const std::string& origin, const std::string& field) {
  require(std::isfinite(v) && v > 0.0, origin, field, "must be a finite number > 0, got " + number(v));
}

void validate_axle(const AxleParameters& a, const DamperParameters& d, const std::string& origin,
                   const std::string& axle) {
  require_positive(a.unsprung_mass, origin, axle + ".unsprung_mass");
  require_positive(a.spring_stiffness, origin, axle + ".spring_stiffness");
  require_positive(a.tyre_stiffness, origin, axle + ".tyre_stiffness");
  require(std::isfinite(a.nominal_damping) && a.nominal_damping >= d.c_min && a.nominal_damping <= d.c_max,
          origin, axle + ".nominal_damping",
          "must lie inside the damping bounds [" + number(d.c_min) + ", " + number(d.c_max) +
              "] N s/m, got " + number(a.nominal_damping));
}

}  // namespace

void validate(const VehicleParameters& p, const std::string& origin) {
  require_positive(p.sprung_mass, origin, "body.sprung_mass");
  require_positive(p.roll_inertia, origin, "body.roll_inertia");
  require_positive(p.pitch_inertia, origin, "body.pitch_inertia");
  require_positive(p.lf, origin, "body.cog_to_front_axle");
  require_positive(p.lr, origin, "body.cog_to_rear_axle");
  require_positive(p.tf, origin, "body.front_half_track");
  require_positive(p.tr, origin, "body.rear_half_track");
  const DamperParameters& d = p.damper;
  require(std::isfinite(d.c_min) && d.c_min >= 0.0, origin, "damper.c_min",
          "must be a finite number >= 0 (a damper can only dissipate), got " + number(d.c_min));
  require(std::isfinite(d.c_max) && d.c_max > 0.0, origin, "damper.c_max",
          "must be a finite number > 0, got " + number(d.c_max));
  require(d.c_min <= d.c_max, origin, "damper.c_min",
          "must not exceed damper.c_max (" + number(d.c_min) + " > " + number(d.c_max) + ")");
  require(std::isfinite(d.time_constant) && d.time_constant >= 0.0, origin, "damper.time_constant",
          "must be a finite number >= 0 s, got " + number(d.time_constant));
  require_positive(d.travel_limit, origin, "damper.travel_limit");
  validate_axle(p.front, d, origin, "front");
  validate_axle(p.rear, d, origin, "rear");
}

}  // namespace semiactive::model
