#include "semiactive/control/road_over_horizon.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace semiactive::control {

namespace {

double offset_gain(double offset_time_s, double ts) {
  if (!(std::isfinite(offset_time_s) && offset_time_s >= 0.0))
    throw std::invalid_argument("preview_offset_time: must be a finite number >= 0 [s], got " +
                                std::to_string(offset_time_s));
  return offset_time_s > 0.0 ? -std::expm1(-ts / offset_time_s) : 1.0;
}

}  // namespace

RoadOverHorizon::RoadOverHorizon(RoadPreviewKind kind, double preview_noise_m, int columns,
                                 double wheelbase_m, double ts, double offset_time_s)
    : kind_(kind),
      columns_(std::max(columns, 1)),
      offset_gain_(offset_gain(offset_time_s, ts)),
      smoother_(preview_noise_m, columns_),
      wheelbase_(wheelbase_m, ts) {}

void RoadOverHorizon::reset() noexcept {
  smoother_.reset();
  wheelbase_.reset();
  offset_.setZero();
  has_offset_ = false;
}

void RoadOverHorizon::record(const model::CornerVector& w) noexcept {
  if (kind_ == RoadPreviewKind::wheelbase) wheelbase_.push(w);
}

void RoadOverHorizon::predict(const ControllerInput& input, const model::CornerVector& w,
                              Eigen::Ref<Eigen::Matrix<double, 4, Eigen::Dynamic>> road) noexcept {
  road.colwise() = w;
  switch (kind_) {
    case RoadPreviewKind::none:
      return;
    case RoadPreviewKind::wheelbase:
      wheelbase_.predict(input.speed_mps, w, road);
      return;
    case RoadPreviewKind::look_ahead: {
      const RoadPreview* p = input.preview;
      const int n = columns_;
      if (p == nullptr || p->periods < n || !p->heights.leftCols(n).allFinite()) return;
      smoother_.smooth(*p, n);
      const auto& h = smoother_.heights();
      const model::CornerVector offset = w - h.col(0);
      if (has_offset_) {
        offset_ += offset_gain_ * (offset - offset_);
      } else {
        offset_ = offset;  // the first reading: the estimator's level now
        has_offset_ = true;
      }
      road.leftCols(n) = h.leftCols(n).colwise() + offset_;
      return;
    }
  }
}

}  // namespace semiactive::control
