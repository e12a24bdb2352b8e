#pragma once
/// The car's sensors: the chosen measurement set (4 corner body accelerations, then 4 unsprung
/// displacements or 4 suspension deflections) read from the true plant, with seeded white noise
/// and a constant bias per channel type.
#include <cstdint>
#include <random>

#include "semiactive/model/full_car_model.hpp"
#include "semiactive/plant/full_car_plant.hpp"

namespace semiactive::plant {

struct SensorSettings {
  model::MeasurementSet set = model::MeasurementSet::slides;
  double acceleration_noise = 0.0;  ///< standard deviation of the accelerometers [m/s^2]
  double position_noise = 0.0;      ///< standard deviation of the displacement / height sensors [m]
  double acceleration_bias = 0.0;   ///< constant offset of the accelerometers [m/s^2]
  double position_bias = 0.0;       ///< constant offset of the displacement sensors [m]
  std::uint64_t seed = 1;           ///< of the noise (std::mt19937_64)
};

class Sensors {
 public:
  explicit Sensors(const SensorSettings& settings);
  /// The measurement now. Advances the noise generator.
  model::MeasurementVector measure(const FullCarPlant& plant);
  /// The same without noise or bias (the truth the observer tries to see).
  static model::MeasurementVector exact(const FullCarPlant& plant, model::MeasurementSet set);
  const SensorSettings& settings() const { return settings_; }

 private:
  SensorSettings settings_;
  std::mt19937_64 generator_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

}  // namespace semiactive::plant
