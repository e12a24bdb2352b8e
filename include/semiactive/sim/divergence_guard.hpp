#pragma once
/// An innovation test around an observer in the loop: the measurements it could not explain. After each
/// update the residual r = y - (C x_hat + D1 w_hat + D2 u_hat) of the finite channels, each divided by its
/// sensor's noise level, is averaged in square over a sliding window; when that mean stays above the
/// threshold (or the estimate is no longer finite), the estimate has diverged: it is reset to the car at rest
/// on a level road, and the reset counted. Sized at construction; update neither allocates nor throws.
#include <memory>

#include "semiactive/model/damping_bounds.hpp"
#include "semiactive/sim/state_estimator.hpp"

namespace semiactive::sim {

struct DivergenceSettings {
  double threshold = 400.0;  ///< mean square normalised residual (a 20-sigma rms error) that means divergence
  int window = 40;  ///< steps averaged (0.2 s at Ts = 5 ms); also the steps after a reset before the next
};

class DivergenceGuard final : public StateEstimator {
 public:
  /// `noise`: each measurement's noise level (8, > 0, in its unit).
  DivergenceGuard(std::unique_ptr<StateEstimator> inner, const model::FullCarModel& car,
                  model::MeasurementSet set, const model::MeasurementVector& noise,
                  DivergenceSettings settings = {});
  void reset(const model::StateVector& x0, const model::CornerVector& w0) override;
  void update(const model::MeasurementVector& y, const model::CornerVector& damping_applied,
              const plant::FullCarPlant& truth) noexcept override;
  const model::StateVector& state() const noexcept override { return inner_->state(); }
  const model::CornerVector& road() const noexcept override { return inner_->road(); }
  bool last_update_ok() const noexcept override { return inner_->last_update_ok() && !reset_now_; }
  /// Resets since the last reset() call.
  int resets() const noexcept { return resets_; }
  /// True when the last update ended in a reset.
  bool reset_in_last_update() const noexcept { return reset_now_; }
  /// The windowed mean square normalised residual after the last update.
  double statistic() const noexcept { return mean_; }

 private:
  std::unique_ptr<StateEstimator> inner_;
  model::MeasurementMap map_;
  model::DeflectionMap deflection_map_;
  model::CornerVector c_nom_;
  model::MeasurementVector inverse_noise_;
  DivergenceSettings settings_;
  Eigen::VectorXd history_;  ///< window: per-step mean square normalised residual
  int next_ = 0, filled_ = 0, quiet_ = 0, resets_ = 0;
  double sum_ = 0.0, mean_ = 0.0;
  bool reset_now_ = false;
};

}  // namespace semiactive::sim
