#pragma once
/// The damping-scheduled observer gain. The damping command c (4, N s/m) is known at every step, so the
/// filter gain may depend on it: M(c) = sum_g w_g(c) M_g over a few designed matrices M_g, with
///   affine:      w = [1, theta_1 .. theta_4],  theta_j = (c_j - c_nom_j) / (c_max - c_min)   (5 gains)
///   multilinear: w_i = alpha_i(c) = prod_j (bit j of i ? t_j : 1 - t_j), t_j = (c_j - c_min)/(c_max - c_min)
///                (16 gains, one per vertex of the damping box, in the order of damping_vertices).
/// Both reproduce their vertex gains exactly at the vertices; c is clamped to the box first (outside it
/// nothing was designed, and a saturated damper never leaves it).
#include <Eigen/Dense>

#include "semiactive/model/full_car_model.hpp"
#include "semiactive/observer/augmented_model.hpp"
#include "semiactive/observer/design_settings.hpp"

namespace semiactive::observer {

inline constexpr int kMaxScheduleGains = 16;
using ScheduleWeights = Eigen::Matrix<double, kMaxScheduleGains, 1>;

/// The box the damping command lives in: [c_min, c_max] per corner around the nominal damping.
struct DampingBox {
  model::CornerVector c_nom = model::CornerVector::Zero();  ///< [N s/m]
  double c_min = 0.0, c_max = 0.0;                          ///< [N s/m]
};
/// The car's damper range and nominal damping.
DampingBox damping_box(const model::FullCarModel& car);

/// 5 (affine) or 16 (multilinear).
int schedule_size(ScheduleKind kind) noexcept;

/// Corner j at c_max when bit j of `index` is set, else c_min (0 <= index < 16).
model::CornerVector box_vertex(const DampingBox& box, int index) noexcept;

/// The weights of the schedule's gains at damping c (first schedule_size(kind) entries; the rest 0).
/// A non-finite c is taken as c_nom. Allocation-free (the observer's real-time path).
void schedule_weights(ScheduleKind kind, const DampingBox& box, const model::CornerVector& c,
                      ScheduleWeights& w) noexcept;

}  // namespace semiactive::observer
