#pragma once
/// The road an MPC predicts with over its horizon, each wheel's (key `preview`): held at its estimate now
/// ("none"), the rear wheels' from the front ones' history ("wheelbase", wheelbase_preview.hpp), or every
/// wheel's from a look-ahead sensor ("look-ahead"), its profile smoothed for the sensor's noise
/// (road_preview_smoother.hpp). The wheelbase preview's profile is used for its changes, added to the
/// estimate of each wheel's road now, so an offset between the front estimate and the road now does not
/// bias the prediction. The look-ahead profile is the road over the whole horizon, the road under the
/// wheels now included, at the estimator's level: the offset between the estimator's road and the
/// profile's column 0 is low-passed with the time constant `offset_time` (a complementary filter). The
/// sensor then gives the road's content faster than that, which the estimator infers from the wheels'
/// motion with its own error, and the estimator the slow level, so the sensor's frame (its height on the
/// body, its drift) does not bias the prediction; offset_time 0 adds the profile's changes to the
/// estimate now.
///
/// Real time: the buffers are sized by the constructor; record() and predict() do not allocate.
#include <Eigen/Core>

#include "semiactive/control/controller.hpp"
#include "semiactive/control/road_preview_smoother.hpp"
#include "semiactive/control/wheelbase_preview.hpp"

namespace semiactive::control {

/// The previewing laws' default time constant of the look-ahead profile's level [s]: on the study's class A
/// road (2 mm sensor) 0.03 to 0.2 s measure the same, 0 (the profile's changes on the estimate now) 8
/// points of the gap to the limit worse (docs/mpc.md).
inline constexpr double kPreviewOffsetTime = 0.1;

/// Where the road over the horizon comes from (key `preview`).
enum class RoadPreviewKind { none, wheelbase, look_ahead };

class RoadOverHorizon {
 public:
  /// @param columns  the road's columns, column j at t + j Ts (the law's horizon, or one more), >= 1
  /// @param preview_noise_m, wheelbase_m, ts  as RoadPreviewSmoother and WheelbasePreview take them
  /// @param offset_time_s  the look-ahead profile's level: time constant of the low-pass on its offset
  ///                       from the estimator's road [s], finite and >= 0 (key `preview_offset_time`)
  /// @throws std::invalid_argument as they do, and "preview_offset_time: ..." for a negative or
  ///         non-finite time constant
  RoadOverHorizon(RoadPreviewKind kind, double preview_noise_m, int columns, double wheelbase_m, double ts,
                  double offset_time_s = 0.0);

  /// Forgets the road behind (a new run).
  void reset() noexcept;
  /// Once every period, whatever the law then does with it: this period's road estimate `w` [m], for the
  /// wheelbase preview's history.
  void record(const model::CornerVector& w) noexcept;
  /// `road` (4 x columns) over the horizon from the estimate now `w` (finite) and the input's speed and
  /// sensor: held where the preview has nothing (no speed, a sensor that does not reach over the horizon).
  void predict(const ControllerInput& input, const model::CornerVector& w,
               Eigen::Ref<Eigen::Matrix<double, 4, Eigen::Dynamic>> road) noexcept;
  /// The low-passed offset of the estimator's road from the look-ahead profile under the wheels [m] (the
  /// last predict() that read the sensor; zero before).
  const model::CornerVector& profile_offset() const noexcept { return offset_; }

 private:
  RoadPreviewKind kind_;
  int columns_;
  double offset_gain_;  // 1 - exp(-Ts / offset_time): the low-pass's gain a period (1 for offset_time 0)
  model::CornerVector offset_ = model::CornerVector::Zero();
  bool has_offset_ = false;
  RoadPreviewSmoother smoother_;
  WheelbasePreview wheelbase_;
};

}  // namespace semiactive::control
