#pragma once
/// What a control law is told about the car: an estimate of the state and the road, updated each period
/// from what an ECU has (the measurement, the damping in force and the time).
#include <utility>

#include "semiactive/model/full_car_model.hpp"
#include "semiactive/observer/extended_observer.hpp"
#include "semiactive/observer/kalman_observer.hpp"

namespace semiactive::observer {

/// An estimator of the state and the road fed what an ECU has each period: the measurement, the
/// damping in force and the time. A simulator may also show it the truth (observe_truth), which only
/// its perfect estimator uses.
class StateEstimator {
 public:
  virtual ~StateEstimator() = default;
  virtual void reset(const model::StateVector& x0, const model::CornerVector& w0) = 0;
  /// A simulator's true state (14) and road under the wheels (4, m) at t_k, given before update();
  /// ignored by every estimator but the perfect one. Real-time path.
  virtual void observe_truth(const model::StateVector& /*x*/, const model::CornerVector& /*w*/) noexcept {}
  /// y[k] (8) just measured at `time` = t_k [s]; `damping_applied` the damping in force over the last
  /// step (4, N s/m). Real-time path for observers.
  virtual void update(const model::MeasurementVector& y, const model::CornerVector& damping_applied,
                      double time) noexcept = 0;
  virtual const model::StateVector& state() const noexcept = 0;
  virtual const model::CornerVector& road() const noexcept = 0;
  /// False when the last update could not use the measurement (for example a NaN in it).
  virtual bool last_update_ok() const noexcept { return true; }
};

/// An online observer of the state and the road as a StateEstimator: built from the observer's own
/// constructor arguments, fed the measurements and the damping applied.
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
using ObserverEstimator = ObserverAdapter<ExtendedObserver>;
/// The time-varying Kalman filter (car, discrete model, settings).
using KalmanEstimator = ObserverAdapter<KalmanObserver>;

}  // namespace semiactive::observer
