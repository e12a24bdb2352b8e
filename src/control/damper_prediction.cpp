#include "semiactive/control/damper_prediction.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace semiactive::control {

model::CornerVector DamperPrediction::linear_damping(const model::DampingBounds& bounds) const noexcept {
  return law == DamperForceLaw::er ? model::CornerVector::Constant(er.c0) : bounds.nominal;
}

double DamperPrediction::authority(double z, double v, double gain_at_reference) const noexcept {
  if (law == DamperForceLaw::linear) return v;
  // tanh through one exp (about half of std::tanh's time here, within 1e-16 absolute), clamped where
  // exp(2 x) would overflow.
  const double x = std::fmin(std::fmax(er.c1 * v + er.k1 * z, -20.0), 20.0);
  const double phi = er.fc * (1.0 - 2.0 / (std::exp(2.0 * x) + 1.0)) / gain_at_reference;
  return phi * v >= 0.0 ? phi : 0.0;  // the valve cannot push: no authority against the rate
}

double DamperPrediction::valve_decay(double ts) const noexcept {
  return time_constant > 0.0 ? std::exp(-ts / time_constant) : 0.0;
}

DamperPrediction damper_prediction(std::string_view name, const model::VehicleParameters& vehicle,
                                   const model::ErDamperLaw& er) {
  DamperPrediction d;
  if (name == "ideal") return d;
  d.time_constant = vehicle.damper.time_constant;
  if (name == "lagged") return d;
  if (name == "er") {
    d.law = DamperForceLaw::er;
    d.er = er;
    return d;
  }
  throw std::invalid_argument("must be \"ideal\", \"lagged\" or \"er\", got \"" + std::string(name) + "\"");
}

}  // namespace semiactive::control
