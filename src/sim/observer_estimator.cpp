#include "semiactive/sim/observer_estimator.hpp"

#include "semiactive/observer/gain_file.hpp"
#include "semiactive/observer/observer_design.hpp"

namespace semiactive::sim {

observer::ObserverGain scenario_observer_gain(const Scenario& scenario, const model::FullCarModel& car) {
  if (!scenario.observer_gain.empty()) return observer::load_gain(scenario.observer_gain);
  observer::DesignSettings settings = scenario.observer_design;
  // Design for the sensors the scenario has (their noise, when it has any).
  if (scenario.sensors.acceleration_noise > 0.0) settings.noise_accel = scenario.sensors.acceleration_noise;
  if (scenario.sensors.position_noise > 0.0) settings.noise_position = scenario.sensors.position_noise;
  return observer::design_observer(car, scenario.ts, scenario.sensors.set, settings);
}

}  // namespace semiactive::sim
