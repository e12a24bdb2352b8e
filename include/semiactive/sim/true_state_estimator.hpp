#pragma once
/// The perfect estimator of the simulator: the yardstick an observer's estimate is measured against.
#include "semiactive/observer/state_estimator.hpp"

namespace semiactive::sim {

/// Hands the controller the true state and road the simulator shows it.
class TrueStateEstimator final : public observer::StateEstimator {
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
