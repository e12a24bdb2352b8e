#include "semiactive/observer/gain_schedule.hpp"

#include <algorithm>
#include <cmath>

namespace semiactive::observer {

DampingBox damping_box(const model::FullCarModel& car) {
  DampingBox box;
  const model::CornerValues nominal = car.parameters().nominal_damping();
  box.c_nom << nominal[0], nominal[1], nominal[2], nominal[3];
  box.c_min = car.parameters().damper.c_min;
  box.c_max = car.parameters().damper.c_max;
  return box;
}

int schedule_size(ScheduleKind kind) noexcept {
  return kind == ScheduleKind::affine ? 1 + model::kCorners : 1 << model::kCorners;
}

model::CornerVector box_vertex(const DampingBox& box, int index) noexcept {
  model::CornerVector c;
  for (int j = 0; j < model::kCorners; ++j) c(j) = (index >> j) & 1 ? box.c_max : box.c_min;
  return c;
}

void schedule_weights(ScheduleKind kind, const DampingBox& box, const model::CornerVector& c,
                      ScheduleWeights& w) noexcept {
  w.setZero();
  const double span = box.c_max - box.c_min;
  model::CornerVector cc;
  for (int j = 0; j < model::kCorners; ++j)
    cc(j) = std::isfinite(c(j)) ? std::clamp(c(j), box.c_min, box.c_max) : box.c_nom(j);
  if (kind == ScheduleKind::affine) {
    w(0) = 1.0;
    for (int j = 0; j < model::kCorners; ++j) w(1 + j) = (cc(j) - box.c_nom(j)) / span;
    return;
  }
  model::CornerVector t;
  for (int j = 0; j < model::kCorners; ++j) t(j) = (cc(j) - box.c_min) / span;
  for (int i = 0; i < (1 << model::kCorners); ++i) {
    double a = 1.0;
    for (int j = 0; j < model::kCorners; ++j) a *= (i >> j) & 1 ? t(j) : 1.0 - t(j);
    w(i) = a;
  }
}

}  // namespace semiactive::observer
