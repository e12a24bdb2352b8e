#include "semiactive/control/road_preview_smoother.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace semiactive::control {

namespace {

/// The weight of a period's profile in the mean square increment: a time constant of 100 periods.
constexpr double kRoughnessForgetting = 0.01;
/// q is kept above this share of the one-column mean square increment: the smoother then averages some
/// tens of columns at most, never the whole horizon, whatever the estimate.
constexpr double kMinIncrementShare = 1e-3;
/// The longer lag [columns] whose increments tell the road's variance from the sensor's.
constexpr int kLongLag = 4;

}  // namespace

RoadPreviewSmoother::RoadPreviewSmoother(double noise_m, int columns)
    : stated_noise_variance_(noise_m * noise_m),
      input_(4, kHistory + std::max(columns, 1)),
      filtered_(4, kHistory + std::max(columns, 1)),
      smoothed_(4, std::max(columns, 1)),
      variance_(static_cast<std::size_t>(kHistory + std::max(columns, 1))),
      predicted_variance_(static_cast<std::size_t>(kHistory + std::max(columns, 1))) {
  if (!(std::isfinite(noise_m) && noise_m >= 0.0))
    throw std::invalid_argument("preview_noise: must be a finite number >= 0 [m], got " +
                                std::to_string(noise_m));
  if (columns < 1) throw std::invalid_argument("road preview smoother: columns must be >= 1");
  input_.setZero();
  filtered_.setZero();
  smoothed_.setZero();
  history_.setZero();
}

void RoadPreviewSmoother::smooth(const RoadPreview& preview, int columns) noexcept {
  const int n = std::clamp(columns, 1, static_cast<int>(smoothed_.cols()));
  const auto y = preview.heights.leftCols(n);
  if (stated_noise_variance_ == 0.0 || n < 2) {
    smoothed_.leftCols(n) = y;
    history_count_ = 0;
    return;
  }
  // The mean squares of the increments over 1 and L columns, over all four wheels, averaged over periods:
  // D_1 = q + 2 r, D_L = L q + 2 r for a random walk read with white noise.
  const int lag = std::min(kLongLag, n - 1);
  const double d1 = (y.rightCols(n - 1) - y.leftCols(n - 1)).squaredNorm() / (4.0 * (n - 1));
  const double dl = (y.rightCols(n - lag) - y.leftCols(n - lag)).squaredNorm() / (4.0 * (n - lag));
  if (mean_square_.x() < 0.0) {
    mean_square_ = {d1, dl};
  } else {
    mean_square_ += kRoughnessForgetting * (Eigen::Vector2d(d1, dl) - mean_square_);
  }
  if (lag >= 2) {
    q_ = std::max((mean_square_.y() - mean_square_.x()) / (lag - 1), kMinIncrementShare * mean_square_.x());
    r_ = std::clamp(0.5 * (mean_square_.x() - q_), 0.0, stated_noise_variance_);
  } else {
    q_ = std::max(mean_square_.x() - 2.0 * stated_noise_variance_, kMinIncrementShare * mean_square_.x());
    r_ = stated_noise_variance_;
  }
  if (!(r_ > 0.0 && q_ > 0.0)) {
    smoothed_.leftCols(n) = y;
    history_count_ = 0;
    return;
  }
  // The profile behind the front of the horizon, as the columns 0 read in the last periods, then this one:
  // the columns the law uses first are smoothed from both sides.
  const int behind = static_cast<int>(std::min<std::int64_t>(history_count_, kHistory));
  const int m = behind + n;
  for (int b = 0; b < behind; ++b)
    input_.col(b) = history_.col(static_cast<Eigen::Index>((history_count_ - behind + b) % kHistory));
  input_.middleCols(behind, n) = y;
  history_.col(static_cast<Eigen::Index>(history_count_ % kHistory)) = y.col(0);
  ++history_count_;
  // Forward: the first column alone (a diffuse prior), then predict (+ q) and correct (r) column by column.
  // The variances and gains are the same for the four wheels.
  filtered_.col(0) = input_.col(0);
  variance_[0] = r_;
  for (int j = 1; j < m; ++j) {
    const auto i = static_cast<std::size_t>(j);
    predicted_variance_[i] = variance_[i - 1] + q_;
    const double gain = predicted_variance_[i] / (predicted_variance_[i] + r_);
    filtered_.col(j) = filtered_.col(j - 1) + gain * (input_.col(j) - filtered_.col(j - 1));
    variance_[i] = (1.0 - gain) * predicted_variance_[i];
  }
  // Backward (RTS): x_j = xf_j + G_j (x_{j+1} - xf_j), G_j = P_j / P_{j+1}^-, down to the horizon's front.
  Eigen::Vector4d next = filtered_.col(m - 1);
  smoothed_.col(n - 1) = next;
  for (int j = m - 2; j >= behind; --j) {
    const auto i = static_cast<std::size_t>(j);
    const double g = variance_[i] / predicted_variance_[i + 1];
    next = filtered_.col(j) + g * (next - filtered_.col(j));
    smoothed_.col(j - behind) = next;
  }
}

}  // namespace semiactive::control
