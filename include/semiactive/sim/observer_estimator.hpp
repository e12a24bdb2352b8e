#pragma once
/// The observers in the loop: the controller sees their estimate of the state and the road. The
/// extended H2 observer (a fixed or scheduled gain) or the time-varying Kalman filter.
#include <memory>
#include <utility>

#include "semiactive/observer/extended_observer.hpp"
#include "semiactive/observer/kalman_observer.hpp"
#include "semiactive/sim/scenario.hpp"
#include "semiactive/sim/state_estimator.hpp"

namespace semiactive::sim {

/// An observer of the state and the road as the loop's estimator: built from the observer's own
/// constructor arguments, fed the measurements and the damping applied (the truth is not used).
template <class Observer>
class ObserverAdapter final : public StateEstimator {
 public:
  template <class... Args>
  explicit ObserverAdapter(Args&&... args) : observer_(std::forward<Args>(args)...) {}
  void reset(const model::StateVector& x0, const model::CornerVector& w0) override {
    observer_.reset(x0, w0);
  }
  void update(const model::MeasurementVector& y, const model::CornerVector& damping_applied,
              double /*time*/) noexcept override {
    observer_.update(y, damping_applied);
  }
  const model::StateVector& state() const noexcept override { return observer_.state(); }
  const model::CornerVector& road() const noexcept override { return observer_.road(); }
  bool last_update_ok() const noexcept override { return observer_.last_update_ok(); }
  const Observer& observer() const noexcept { return observer_; }

 private:
  Observer observer_;
};

/// The extended H2 observer (car, gain).
using ObserverEstimator = ObserverAdapter<observer::ExtendedObserver>;
/// The time-varying Kalman filter (car, discrete model, settings).
using KalmanEstimator = ObserverAdapter<observer::KalmanObserver>;

/// The Kalman filter's settings for a scenario: its [control] kalman_road_noise, kalman_state_noise and
/// kalman_force_noise, the scenario's road model (lambda) and sensor noise (the design defaults when the
/// sensors have none).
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
