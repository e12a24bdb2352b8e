#include "semiactive/plant/sensors.hpp"

#include <cmath>
#include <stdexcept>

namespace semiactive::plant {

Sensors::Sensors(const SensorSettings& settings) : settings_(settings), generator_(settings.seed) {
  auto check = [](double v, const char* field) {
    if (!std::isfinite(v) || v < 0.0)
      throw std::invalid_argument(std::string("sensors.") + field + ": must be finite and >= 0");
  };
  check(settings.acceleration_noise, "acceleration_noise");
  check(settings.position_noise, "position_noise");
  if (!std::isfinite(settings.acceleration_bias))
    throw std::invalid_argument("sensors.acceleration_bias: must be finite");
  if (!std::isfinite(settings.position_bias))
    throw std::invalid_argument("sensors.position_bias: must be finite");
}

model::MeasurementVector Sensors::exact(const FullCarPlant& plant, model::MeasurementSet set) {
  const model::FullCarModel& car = plant.car();
  const model::StateVector x = plant.state();
  const model::StateVector xdot = plant.derivative();
  model::MeasurementVector y;
  y.head<4>() = car.corner_map() * xdot.segment<3>(model::state::velocity);
  if (set == model::MeasurementSet::slides) {
    y.tail<4>() = x.segment<4>(model::state::wheel_fl);
  } else {
    y.tail<4>() = car.deflection(x);
  }
  return y;
}

model::MeasurementVector Sensors::measure(const FullCarPlant& plant) {
  model::MeasurementVector y = exact(plant, settings_.set);
  for (int i = 0; i < 4; ++i)
    y(i) += settings_.acceleration_bias + settings_.acceleration_noise * normal_(generator_);
  for (int i = 4; i < 8; ++i)
    y(i) += settings_.position_bias + settings_.position_noise * normal_(generator_);
  return y;
}

}  // namespace semiactive::plant
