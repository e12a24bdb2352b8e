#include "semiactive/sim/observer_estimator.hpp"

#include "semiactive/control_setup/estimator_setup.hpp"
#include "semiactive/sim/true_state_estimator.hpp"

namespace semiactive::sim {

observer::KalmanSettings scenario_kalman_settings(const Scenario& scenario) {
  return control_setup::kalman_settings(scenario.control_setup());
}

std::unique_ptr<observer::StateEstimator> make_state_estimator(const Scenario& scenario,
                                                               const model::FullCarModel& car) {
  if (scenario.estimation == Estimation::true_state) return std::make_unique<TrueStateEstimator>();
  return control_setup::make_online_estimator(scenario.control_setup(), car);
}

observer::ObserverGain scenario_observer_gain(const Scenario& scenario, const model::FullCarModel& car) {
  return control_setup::observer_gain(scenario.control_setup(), car);
}

}  // namespace semiactive::sim
