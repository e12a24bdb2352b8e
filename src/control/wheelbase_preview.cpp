#include "semiactive/control/wheelbase_preview.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace semiactive::control {

WheelbasePreview::WheelbasePreview(double wheelbase_m, double ts)
    : wheelbase_m_(wheelbase_m), ts_(ts), front_(Eigen::Matrix<double, 2, kWheelbaseHistory>::Zero()) {
  if (!(std::isfinite(wheelbase_m) && wheelbase_m > 0.0))
    throw std::invalid_argument("wheelbase preview: the wheelbase must be finite and > 0 [m], got " +
                                std::to_string(wheelbase_m));
  if (!(std::isfinite(ts) && ts > 0.0))
    throw std::invalid_argument("wheelbase preview: the control period must be finite and > 0 [s], got " +
                                std::to_string(ts));
}

void WheelbasePreview::push(const model::CornerVector& w) noexcept {
  Eigen::Vector2d front = w.head<2>();
  if (!front.allFinite())
    front = count_ > 0
                ? Eigen::Vector2d(front_.col(static_cast<Eigen::Index>((count_ - 1) % kWheelbaseHistory)))
                : Eigen::Vector2d::Zero();
  front_.col(static_cast<Eigen::Index>(count_ % kWheelbaseHistory)) = front;
  ++count_;
}

Eigen::Vector2d WheelbasePreview::front_at(double back) const noexcept {
  const double b = std::fmin(std::fmax(back, 0.0), static_cast<double>(count_ - 1));
  const auto i0 = static_cast<std::int64_t>(std::floor(b));
  const std::int64_t i1 = std::min<std::int64_t>(i0 + 1, count_ - 1);
  const double f = b - static_cast<double>(i0);
  auto column = [&](std::int64_t back_index) {
    return front_.col(static_cast<Eigen::Index>((count_ - 1 - back_index) % kWheelbaseHistory));
  };
  return (1.0 - f) * column(i0) + f * column(i1);
}

bool WheelbasePreview::predict(double speed_mps, const model::CornerVector& w,
                               Eigen::Ref<Eigen::Matrix<double, 4, Eigen::Dynamic>> road) const noexcept {
  if (!(std::isfinite(speed_mps) && speed_mps > 0.0)) return false;
  // The rear wheels reach the road the front ones are on now after L / v: the delay in periods.
  const double delay = wheelbase_m_ / (speed_mps * ts_);
  if (delay >= static_cast<double>(std::min<std::int64_t>(count_, kWheelbaseHistory - 1))) return false;
  const Eigen::Vector2d at_rear_now = front_at(delay);
  for (Eigen::Index j = 1; j < road.cols(); ++j) {
    const double back = delay - static_cast<double>(j);  // periods ago the front was where the rear is at j
    const Eigen::Vector2d front_then = back > 0.0 ? front_at(back) : Eigen::Vector2d(w.head<2>());
    road.col(j).tail<2>() = w.tail<2>() + (front_then - at_rear_now);
  }
  return true;
}

}  // namespace semiactive::control
