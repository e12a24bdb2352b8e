#pragma once
/// The estimator in the loop a scenario asks for: the true state (the yardstick), or an online observer
/// of its controller side (control_setup/estimator_setup.hpp).
#include <memory>

#include "semiactive/model/full_car_model.hpp"
#include "semiactive/observer/kalman_settings.hpp"
#include "semiactive/observer/observer_gain.hpp"
#include "semiactive/observer/state_estimator.hpp"
#include "semiactive/sim/scenario.hpp"

namespace semiactive::sim {

/// control_setup::kalman_settings of the scenario's controller side.
observer::KalmanSettings scenario_kalman_settings(const Scenario& scenario);

/// The estimator a scenario asks for: the true state (TrueStateEstimator), or
/// control_setup::make_online_estimator (the extended observer with scenario_observer_gain(), or the
/// Kalman filter with scenario_kalman_settings()).
std::unique_ptr<observer::StateEstimator> make_state_estimator(const Scenario& scenario,
                                                               const model::FullCarModel& car);

/// control_setup::observer_gain of the scenario's controller side: its gain file, a shipped gain or one
/// designed now. Throws std::invalid_argument for a scenario with observer = "kalman".
observer::ObserverGain scenario_observer_gain(const Scenario& scenario, const model::FullCarModel& car);

}  // namespace semiactive::sim
