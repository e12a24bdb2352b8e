#pragma once
/// Parameters of the 7-DOF full-car vertical model, SI units throughout.
#include <string>

#include "semiactive/model/corner.hpp"

namespace semiactive::model {

/// One axle's suspension and wheel (both corners of an axle are equal).
struct AxleParameters {
  double unsprung_mass = 0.0;     ///< mus [kg], per wheel
  double spring_stiffness = 0.0;  ///< k [N/m], per corner
  double nominal_damping = 0.0;   ///< c_nom [N s/m], per corner
  double tyre_stiffness = 0.0;    ///< kt [N/m], per wheel
};

/// Semi-active damper range and dynamics (the same for the four dampers).
struct DamperParameters {
  double c_min = 0.0;          ///< smallest damping [N s/m]
  double c_max = 0.0;          ///< largest damping [N s/m]
  double time_constant = 0.0;  ///< first-order lag of the damping on the command [s] (0: none)
  double travel_limit = 0.0;   ///< admissible suspension deflection, +/- [m]
};

/// Elastic bump (compression) and rebound (extension) stops at both ends of the suspension travel, the
/// same at the four corners. Beyond the clearance damper.travel_limit, by a penetration e > 0, a stop
/// pushes back with the progressive force F = k e (1 + e / e_p) [N] (stiffness k (1 + 2 e / e_p)).
struct StopParameters {
  double stiffness = 1.0e5;   ///< k, stiffness at first contact [N/m]
  double progression = 0.01;  ///< e_p, penetration at which the force is twice k e [m]
};

struct VehicleParameters {
  std::string name;            ///< short name, e.g. "sedan"
  std::string source;          ///< where the numbers come from
  double sprung_mass = 0.0;    ///< ms [kg]
  double roll_inertia = 0.0;   ///< Ix [kg m^2], about the longitudinal axis through the CoG
  double pitch_inertia = 0.0;  ///< Iy [kg m^2], about the lateral axis through the CoG
  double lf = 0.0;             ///< CoG to front axle [m]
  double lr = 0.0;             ///< CoG to rear axle [m]
  double tf = 0.0;             ///< front half track [m]
  double tr = 0.0;             ///< rear half track [m]
  AxleParameters front;
  AxleParameters rear;
  DamperParameters damper;
  StopParameters stops;

  double wheelbase() const { return lf + lr; }
  const AxleParameters& axle(int corner) const { return is_front(corner) ? front : rear; }
  /// Nominal damping of each corner [N s/m].
  CornerValues nominal_damping() const {
    return {front.nominal_damping, front.nominal_damping, rear.nominal_damping, rear.nominal_damping};
  }
  /// Static load of each tyre on the ground [N] (sprung share by the axle distances plus the wheel).
  CornerValues static_tyre_load(double gravity = 9.81) const;
};

/// Throws std::invalid_argument naming the field and the reason when a value is not physical: not finite
/// or not positive, orders of magnitude away from a road vehicle's (masses, stiffnesses, lengths, radii of
/// gyration, damping, travel: each has a stated range), or giving an axle's quarter-car body frequency
/// outside [0.5, 5] Hz or its wheel-hop frequency outside [3, 50] Hz.
/// `origin` (a file name) prefixes the message.
void validate(const VehicleParameters& p, const std::string& origin = "vehicle");

}  // namespace semiactive::model
