#pragma once
/// Exact (zero-order hold) discretisation through the matrix exponential of the augmented matrix:
///   exp([[A, B], [0, 0]] Ts) = [[Ad, Bd], [0, I]].
#include <Eigen/Dense>

#include "semiactive/model/full_car_model.hpp"

namespace semiactive::model {

inline constexpr double kDefaultSamplingPeriod = 0.005;  ///< Ts [s]

/// Ad = exp(A Ts), Bd = int_0^Ts exp(A s) ds B. Throws std::invalid_argument when ts <= 0 or not finite.
void zero_order_hold(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double ts, Eigen::MatrixXd& Ad,
                     Eigen::MatrixXd& Bd);

/// x[k+1] = Ad x[k] + B1d w[k] + B2d u[k],  y[k] = C x[k] + D1 w[k] + D2 u[k] (outputs sampled).
struct DiscreteModel {
  double ts = kDefaultSamplingPeriod;
  StateMatrix Ad;
  InputMatrix B1d, B2d;
  MeasurementMap measurements;
};

DiscreteModel discretise(const FullCarModel& model, double ts = kDefaultSamplingPeriod,
                         MeasurementSet set = MeasurementSet::slides);

}  // namespace semiactive::model
