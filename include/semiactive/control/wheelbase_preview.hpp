#pragma once
/// The wheelbase preview: the rear wheels meet the road the front ones met L / v earlier, so the front
/// wheels' road estimates of the last periods are the rear wheels' road ahead, with no sensor. A ring buffer
/// of the front estimates (fl, fr), read at the fractional delay L / (v Ts) by linear interpolation.
///
/// The rear's road over the horizon is its estimate now plus the front road's change since the front was
/// where the rear is now: an offset between the front and the rear estimates does not bias it. Beyond the
/// delay the front's road is not known yet: it is held at the front's estimate now.
///
/// Real time: the buffer is sized by the constructor; push() and predict() do not allocate.
#include <Eigen/Core>
#include <cstdint>

#include "semiactive/model/full_car_model.hpp"

namespace semiactive::control {

/// The periods of front-road history kept: L / v up to this many periods (5.12 s at Ts = 5 ms: down to about
/// 0.5 m/s for a 2.7 m wheelbase).
inline constexpr int kWheelbaseHistory = 1024;

class WheelbasePreview {
 public:
  /// @param wheelbase_m  L [m], > 0;  @param ts  the control period [s], > 0
  /// @throws std::invalid_argument for a wheelbase or a period that is not finite and > 0
  WheelbasePreview(double wheelbase_m, double ts);

  /// Forgets the history (a new run).
  void reset() noexcept { count_ = 0; }
  /// Records the front wheels' road estimate of this period (rows fl, fr of `w` [m]); called once every
  /// period, so that the history keeps its time base: an estimate that is not finite (a fault) is recorded
  /// as the last finite one (0 before any).
  void push(const model::CornerVector& w) noexcept;
  /// Writes the rear rows (rl, rr) of columns 1.. of `road` (4 x columns, column j at t + j Ts), column 0
  /// being this period's estimate `w` (pushed already); the front rows are left as they are. Leaves `road`
  /// alone when the speed is not finite and > 0, or the car has not yet driven L since reset() (or drives
  /// slower than the history reaches). Returns whether it wrote.
  bool predict(double speed_mps, const model::CornerVector& w,
               Eigen::Ref<Eigen::Matrix<double, 4, Eigen::Dynamic>> road) const noexcept;

 private:
  /// The front road `back` periods before the newest estimate, interpolated (0 <= back <= count_ - 1).
  Eigen::Vector2d front_at(double back) const noexcept;

  double wheelbase_m_, ts_;
  Eigen::Matrix<double, 2, kWheelbaseHistory> front_;  // (fl, fr) estimates, ring buffer
  std::int64_t count_ = 0;                             // estimates pushed since reset()
};

}  // namespace semiactive::control
