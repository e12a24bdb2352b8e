#include "semiactive/control/road_over_horizon.hpp"

#include <algorithm>

namespace semiactive::control {

RoadOverHorizon::RoadOverHorizon(RoadPreviewKind kind, double preview_noise_m, int columns,
                                 double wheelbase_m, double ts)
    : kind_(kind),
      columns_(std::max(columns, 1)),
      smoother_(preview_noise_m, columns_),
      wheelbase_(wheelbase_m, ts) {}

void RoadOverHorizon::reset() noexcept {
  smoother_.reset();
  wheelbase_.reset();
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
      for (int j = 1; j < n; ++j) road.col(j) = w + (h.col(j) - h.col(0));
      return;
    }
  }
}

}  // namespace semiactive::control
