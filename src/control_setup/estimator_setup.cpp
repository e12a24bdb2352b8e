#include "semiactive/control_setup/estimator_setup.hpp"

#include <stdexcept>
#include <string>

#include "semiactive/model/discretisation.hpp"
#include "semiactive/observer/state_estimator.hpp"
#include "semiactive/observer_design/gain_source.hpp"

namespace semiactive::control_setup {

namespace {

/// The setup's [observer] design for the sensors it has (their noise, when it has any).
observer::DesignSettings design_settings(const ControlSetup& setup) {
  observer::DesignSettings settings = setup.observer_design;
  if (setup.acceleration_noise > 0.0) settings.noise_accel = setup.acceleration_noise;
  if (setup.position_noise > 0.0) settings.noise_position = setup.position_noise;
  return settings;
}

}  // namespace

observer::KalmanSettings kalman_settings(const ControlSetup& setup) {
  observer::KalmanSettings settings = setup.kalman;
  settings.lambda = setup.observer_design.lambda;
  settings.state_scale = setup.observer_design.state_scale;
  // The filter's R is the sensors' noise; ideal sensors get the design's default levels (R > 0).
  settings.noise_accel =
      setup.acceleration_noise > 0.0 ? setup.acceleration_noise : setup.observer_design.noise_accel;
  settings.noise_position =
      setup.position_noise > 0.0 ? setup.position_noise : setup.observer_design.noise_position;
  // The filter models the dampers the car has unless told to take F = c v.
  if (setup.kalman_plant_force_law) settings.er_damper = setup.er_damper;
  return settings;
}

observer::ObserverGain observer_gain(const ControlSetup& setup, const model::FullCarModel& car) {
  if (setup.observer == ObserverKind::kalman) {
    throw std::invalid_argument(setup.file.string() +
                                ": control.observer: \"kalman\" has no observer gain; the estimator must be "
                                "built with make_online_estimator");
  }
  const observer_design::GainRequest request{setup.observer_gain, design_settings(setup),
                                             setup.file.string() + ": control.observer_gain",
                                             setup.vehicle_file};
  return observer_design::observer_gain_for(request, car,
                                            model::discretise(car, setup.ts, setup.measurements));
}

std::unique_ptr<observer::StateEstimator> make_online_estimator(const ControlSetup& setup,
                                                                const model::FullCarModel& car) {
  if (setup.estimation != Estimation::observer)
    throw std::invalid_argument(
        setup.file.string() +
        ": control.estimation: an online estimator estimates from the measurements, it "
        "needs \"observer\" (the setup asks for \"true-state\")");
  if (setup.observer == ObserverKind::kalman) {
    const observer::KalmanSettings settings = kalman_settings(setup);
    return std::make_unique<observer::KalmanEstimator>(
        car, model::discretise(car, setup.ts, setup.measurements), settings);
  }
  return std::make_unique<observer::ObserverEstimator>(car, observer_gain(setup, car));
}

}  // namespace semiactive::control_setup
