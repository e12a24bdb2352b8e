#pragma once
/// The observer's augmented model: the discrete full car plus a model of the road under the wheels.
///
///   [x; w][k+1] = A_obs [x; w][k] + B_obs u[k],   A_obs = [[Ad, B1d], [0, lambda I]],  B_obs = [B2d; 0]
///   y[k]        = C_obs [x; w][k] + D u[k],       C_obs = [C, D1],                     D = D2
///
/// x (14): the car's state [q; q_dot] (m, rad, m/s, rad/s); w (4): road heights fl, fr, rl, rr (m);
/// u (4): damper force beyond the nominal c_nom z_def_dot (N). lambda = 1 is the slides' constant road,
/// lambda < 1 a leaky road model (the estimate follows the road relative to its recent mean).
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "semiactive/model/discretisation.hpp"

namespace semiactive::observer {

inline constexpr int kAugmentedStates = model::kStates + model::kRoadInputs;  ///< 18
inline constexpr int kOutputs = model::kMeasurements;                         ///< 8
inline constexpr int kInputs = model::kDamperInputs;                          ///< 4

using AugmentedVector = Eigen::Matrix<double, kAugmentedStates, 1>;                 ///< 18
using AugmentedMatrix = Eigen::Matrix<double, kAugmentedStates, kAugmentedStates>;  ///< 18 x 18
using AugmentedInputMatrix = Eigen::Matrix<double, kAugmentedStates, kInputs>;      ///< 18 x 4
using AugmentedOutputMatrix = Eigen::Matrix<double, kOutputs, kAugmentedStates>;    ///< 8 x 18
using FeedthroughMatrix = Eigen::Matrix<double, kOutputs, kInputs>;                 ///< 8 x 4
using GainMatrix = Eigen::Matrix<double, kAugmentedStates, kOutputs>;               ///< 18 x 8
using OutputVector = Eigen::Matrix<double, kOutputs, 1>;                            ///< 8

struct AugmentedModel {
  double ts = model::kDefaultSamplingPeriod;  ///< sampling period [s]
  double lambda = 1.0;                        ///< road model w[k+1] = lambda w[k]
  model::MeasurementSet set = model::MeasurementSet::slides;
  AugmentedMatrix A;                           ///< A_obs, 18 x 18
  AugmentedInputMatrix B;                      ///< B_obs, 18 x 4 [state units / N]
  AugmentedOutputMatrix C;                     ///< C_obs, 8 x 18
  FeedthroughMatrix D;                         ///< D2, 8 x 4 [m/s^2 / N] (accelerations only)
  std::vector<std::string> state_names;        ///< 18: the car's 14, then road_fl .. road_rr
  std::vector<std::string> measurement_names;  ///< 8
};

/// Throws std::invalid_argument when lambda is not in (0, 1] (the observer needs A_obs invertible
/// for its filtered form, and a road model with |lambda| > 1 would be unstable).
AugmentedModel augment(const model::DiscreteModel& discrete, double lambda);

/// The default road model of a measurement set: 1 for `slides` (constant road, observable),
/// 0.98 for `production` (lambda = 1 is not detectable there, see docs/observer.md).
double default_lambda(model::MeasurementSet set);

}  // namespace semiactive::observer
