#pragma once
/// What the controller is told about the car: the true state and road (a perfect estimator, the
/// yardstick) or an observer's estimate from the measurements.
#include "semiactive/model/full_car_model.hpp"

namespace semiactive::sim {

/// An estimator of the state and the road fed what an ECU has each period: the measurement, the
/// damping in force and the time. The simulator also shows it the truth (observe_truth), which only
/// the perfect estimator uses.
class StateEstimator {
 public:
  virtual ~StateEstimator() = default;
  virtual void reset(const model::StateVector& x0, const model::CornerVector& w0) = 0;
  /// The simulator's true state (14) and road under the wheels (4, m) at t_k, given before update();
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

/// Hands the controller the true state and road the simulator shows it.
class TrueStateEstimator final : public StateEstimator {
 public:
  void reset(const model::StateVector& x0, const model::CornerVector& w0) override {
    x_ = x0;
    w_ = w0;
  }
  void observe_truth(const model::StateVector& x, const model::CornerVector& w) noexcept override {
    x_ = x;
    w_ = w;
  }
  void update(const model::MeasurementVector&, const model::CornerVector&, double) noexcept override {}
  const model::StateVector& state() const noexcept override { return x_; }
  const model::CornerVector& road() const noexcept override { return w_; }

 private:
  model::StateVector x_ = model::StateVector::Zero();
  model::CornerVector w_ = model::CornerVector::Zero();
};

}  // namespace semiactive::sim
