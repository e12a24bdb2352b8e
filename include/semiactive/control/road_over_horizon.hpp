#pragma once
/// The road an MPC predicts with over its horizon, each wheel's (key `preview`): held at its estimate now
/// ("none"), the rear wheels' from the front ones' history ("wheelbase", wheelbase_preview.hpp), or every
/// wheel's from a look-ahead sensor ("look-ahead"), its profile smoothed for the sensor's noise
/// (road_preview_smoother.hpp). A previewed profile is used for its changes, added to the estimate of each
/// wheel's road now, so an offset between the sensor (or the front estimate) and the estimator's road does
/// not bias the prediction.
///
/// Real time: the buffers are sized by the constructor; record() and predict() do not allocate.
#include <Eigen/Core>

#include "semiactive/control/controller.hpp"
#include "semiactive/control/road_preview_smoother.hpp"
#include "semiactive/control/wheelbase_preview.hpp"

namespace semiactive::control {

/// Where the road over the horizon comes from (key `preview`).
enum class RoadPreviewKind { none, wheelbase, look_ahead };

class RoadOverHorizon {
 public:
  /// @param columns  the road's columns, column j at t + j Ts (the law's horizon, or one more), >= 1
  /// @param preview_noise_m, wheelbase_m, ts  as RoadPreviewSmoother and WheelbasePreview take them
  /// @throws std::invalid_argument as they do
  RoadOverHorizon(RoadPreviewKind kind, double preview_noise_m, int columns, double wheelbase_m, double ts);

  /// Forgets the road behind (a new run).
  void reset() noexcept;
  /// Once every period, whatever the law then does with it: this period's road estimate `w` [m], for the
  /// wheelbase preview's history.
  void record(const model::CornerVector& w) noexcept;
  /// `road` (4 x columns) over the horizon from the estimate now `w` (finite) and the input's speed and
  /// sensor: held where the preview has nothing (no speed, a sensor that does not reach over the horizon).
  void predict(const ControllerInput& input, const model::CornerVector& w,
               Eigen::Ref<Eigen::Matrix<double, 4, Eigen::Dynamic>> road) noexcept;

 private:
  RoadPreviewKind kind_;
  int columns_;
  RoadPreviewSmoother smoother_;
  WheelbasePreview wheelbase_;
};

}  // namespace semiactive::control
