#pragma once
/// The observers in the loop: the controller sees their estimate of the state and the road. The
/// extended H2 observer (a fixed or scheduled gain) or the time-varying Kalman filter.
#include <memory>

#include "semiactive/observer/extended_observer.hpp"
#include "semiactive/observer/kalman_observer.hpp"
#include "semiactive/sim/scenario.hpp"
#include "semiactive/sim/state_estimator.hpp"

namespace semiactive::sim {

class ObserverEstimator final : public StateEstimator {
 public:
  ObserverEstimator(const model::FullCarModel& car, const observer::ObserverGain& gain)
      : observer_(car, gain) {}
  void reset(const model::StateVector& x0, const model::CornerVector& w0) override {
    observer_.reset(x0, w0);
  }
  void update(const model::MeasurementVector& y, const model::CornerVector& damping_applied,
              const plant::FullCarPlant&) noexcept override {
    observer_.update(y, damping_applied);  // the truth is not used
  }
  const model::StateVector& state() const noexcept override { return observer_.state(); }
  const model::CornerVector& road() const noexcept override { return observer_.road(); }
  bool last_update_ok() const noexcept override { return observer_.last_update_ok(); }

 private:
  observer::ExtendedObserver observer_;
};

class KalmanEstimator final : public StateEstimator {
 public:
  KalmanEstimator(const model::FullCarModel& car, const model::DiscreteModel& discrete,
                  const observer::KalmanSettings& settings)
      : observer_(car, discrete, settings) {}
  void reset(const model::StateVector& x0, const model::CornerVector& w0) override {
    observer_.reset(x0, w0);
  }
  void update(const model::MeasurementVector& y, const model::CornerVector& damping_applied,
              const plant::FullCarPlant&) noexcept override {
    observer_.update(y, damping_applied);  // the truth is not used
  }
  const model::StateVector& state() const noexcept override { return observer_.state(); }
  const model::CornerVector& road() const noexcept override { return observer_.road(); }
  bool last_update_ok() const noexcept override { return observer_.last_update_ok(); }
  const observer::KalmanObserver& observer() const noexcept { return observer_; }

 private:
  observer::KalmanObserver observer_;
};

/// The Kalman filter's settings for a scenario: its [control] kalman_road_noise, kalman_state_noise and
/// kalman_force_noise,
/// the scenario's road model (lambda) and sensor noise (the design defaults when the sensors have none).
observer::KalmanSettings scenario_kalman_settings(const Scenario& scenario);

/// The estimator a scenario asks for: the true state, the extended observer with
/// scenario_observer_gain(), or the Kalman filter with scenario_kalman_settings().
std::unique_ptr<StateEstimator> make_state_estimator(const Scenario& scenario,
                                                     const model::FullCarModel& car);

/// The observer gain a scenario asks for: its gain file when given; else a gain shipped in
/// data/observers/ made with exactly the scenario's [observer] settings and sensor noise for this car;
/// else designed now (once per process and settings: about a second for the default nominal design,
/// minutes of CSDP for the scheduled option). Throws std::invalid_argument for a scenario with
/// observer = "kalman" (it has no gain: a caller that builds the gain observer for it would silently run
/// the wrong estimator; use make_state_estimator).
observer::ObserverGain scenario_observer_gain(const Scenario& scenario, const model::FullCarModel& car);

}  // namespace semiactive::sim
