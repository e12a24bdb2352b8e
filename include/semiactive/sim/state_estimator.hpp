#pragma once
/// What the controller is told about the car: the true state and road (a perfect estimator, the
/// yardstick) or an observer's estimate from the measurements.
#include <memory>

#include "semiactive/model/full_car_model.hpp"
#include "semiactive/plant/full_car_plant.hpp"

namespace semiactive::sim {

class StateEstimator {
 public:
  virtual ~StateEstimator() = default;
  virtual void reset(const model::StateVector& x0, const model::CornerVector& w0) = 0;
  /// y[k] just measured; `damping_applied` the damping in force over the last step [N s/m];
  /// `truth` only for the perfect estimator. Real-time path for observers.
  virtual void update(const model::MeasurementVector& y, const model::CornerVector& damping_applied,
                      const plant::FullCarPlant& truth) noexcept = 0;
  virtual const model::StateVector& state() const noexcept = 0;
  virtual const model::CornerVector& road() const noexcept = 0;
  /// False when the last update could not use the measurement (for example a NaN in it).
  virtual bool last_update_ok() const noexcept { return true; }
};

/// Hands the controller the plant's true state and road.
class TrueStateEstimator final : public StateEstimator {
 public:
  void reset(const model::StateVector& x0, const model::CornerVector& w0) override {
    x_ = x0;
    w_ = w0;
  }
  void update(const model::MeasurementVector&, const model::CornerVector&,
              const plant::FullCarPlant& truth) noexcept override {
    x_ = truth.state();
    w_ = truth.road();
  }
  const model::StateVector& state() const noexcept override { return x_; }
  const model::CornerVector& road() const noexcept override { return w_; }

 private:
  model::StateVector x_ = model::StateVector::Zero();
  model::CornerVector w_ = model::CornerVector::Zero();
};

}  // namespace semiactive::sim
