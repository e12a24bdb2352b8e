#pragma once
/// The look-ahead sensor's profile of each wheel's road, smoothed for the MPC's prediction. A sensor's
/// profile points carry their own noise (camera or lidar: a few mm), and on a smooth road at speed that
/// noise is larger than the road's change from one period to the next: the prediction would plan against
/// bumps that are not there.
///
/// Model of each wheel's previewed road, column j at t + j Ts: a random walk, h_{j+1} = h_j + e_j with
/// Var e = q (the road's increment over one period's travel: an ISO 8608 road with waviness 2 is one), read
/// with white noise of variance r = noise^2. The heights are the fixed-interval smoother's (Rauch, Tung
/// and Striebel) of the columns the sensor reached, preceded by the first columns of the last kHistory
/// periods (the road just behind): a forward Kalman filter from a diffuse start, then the backward pass. q
/// and r are estimated from the profile itself: the mean squares of its increments over one and over L = 4
/// columns are q + 2 r and L q + 2 r (all four wheels, averaged over the periods by an exponential mean over
/// about 0.5 s), so the smoothing follows the road's roughness and the car's speed; r is at most the sensor's
/// stated noise (a sensor that interpolates between its points is less noisy between them than at them). The
/// road's own content shorter than two periods' travel, which the columns cannot resolve, counts as noise
/// too: it is smoothed away with it.
///
/// Real time: the buffers are sized by the constructor; smooth() does not allocate.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "semiactive/control/controller.hpp"

namespace semiactive::control {

class RoadPreviewSmoother {
 public:
  /// @param noise_m  the sensor's noise, standard deviation of a profile point [m], >= 0 (0: no smoothing)
  /// @param columns  the most columns smoothed (the law's horizon plus one), >= 1
  /// @throws std::invalid_argument "preview_noise: ..." for a negative or non-finite noise
  RoadPreviewSmoother(double noise_m, int columns);

  /// Smooths the first `columns` (<= the constructor's) of `preview`, which must be finite there.
  void smooth(const RoadPreview& preview, int columns) noexcept;
  /// The smoothed heights [m], 4 x columns (the last smooth()).
  const Eigen::Matrix<double, 4, Eigen::Dynamic>& heights() const noexcept { return smoothed_; }
  /// The road's estimated increment over one period's travel, q [m^2], and the sensor's noise variance r
  /// [m^2] (the last smooth(); 0 before any).
  double increment_variance() const noexcept { return q_; }
  double noise_variance() const noexcept { return r_; }
  /// Forgets the road's roughness and the profile behind.
  void reset() noexcept {
    mean_square_.setConstant(-1.0);
    q_ = r_ = 0.0;
    history_count_ = 0;
  }

  /// The columns 0 of the last periods kept: the profile behind the horizon's front that the smoother
  /// also reads (at a steady speed, the road the front wheels have just passed).
  static constexpr int kHistory = 16;

 private:
  double stated_noise_variance_;
  Eigen::Vector2d mean_square_ = Eigen::Vector2d::Constant(-1.0);  ///< D_1, D_L; < 0: none yet
  double q_ = 0.0, r_ = 0.0;
  Eigen::Matrix<double, 4, Eigen::Dynamic> input_, filtered_, smoothed_;  ///< history + columns; columns
  Eigen::Matrix<double, 4, kHistory> history_;                            ///< ring of the columns 0
  std::int64_t history_count_ = 0;                                        ///< columns 0 pushed since reset
  std::vector<double> variance_, predicted_variance_;  ///< P_j and P_j^- of the forward filter
};

}  // namespace semiactive::control
