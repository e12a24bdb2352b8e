#pragma once
/// The online estimator a control setup asks for: the extended H2 observer with its gain (a gain file, a
/// gain shipped in data/observers/, or designed at start-up) or the time-varying Kalman filter.
#include <memory>

#include "semiactive/control_setup/control_setup.hpp"
#include "semiactive/model/full_car_model.hpp"
#include "semiactive/observer/observer_gain.hpp"
#include "semiactive/observer/state_estimator.hpp"

namespace semiactive::control_setup {

/// The Kalman filter's settings: the setup's kalman_road_noise, kalman_state_noise and kalman_force_noise,
/// its road model (lambda) and sensor noise (the design defaults when the sensors have none).
observer::KalmanSettings kalman_settings(const ControlSetup& setup);

/// The observer gain a setup asks for: its gain file when given (checked against the car, the measurement
/// set and Ts); else a gain shipped in data/observers/ made with exactly the setup's [observer] settings and
/// sensor noise for this car; else designed now, once per process and settings
/// (observer_design/gain_source.hpp). Throws std::invalid_argument for a
/// setup with observer = "kalman" (it has no gain: a caller that builds the gain observer for it would
/// silently run the wrong estimator).
observer::ObserverGain observer_gain(const ControlSetup& setup, const model::FullCarModel& car);

/// The extended observer with observer_gain() or the Kalman filter with kalman_settings(), discretised at
/// the setup's Ts and measurement set. Throws std::invalid_argument for Estimation::true_state (an estimate
/// from measurements is asked for, not the truth).
std::unique_ptr<observer::StateEstimator> make_online_estimator(const ControlSetup& setup,
                                                                const model::FullCarModel& car);

}  // namespace semiactive::control_setup
