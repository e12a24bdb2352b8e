#pragma once
/// The time-varying (LPV) Kalman filter of the augmented model [x; w]: an alternative to the fixed or
/// scheduled gain of ExtendedObserver. Each step it propagates the error covariance with the model at
/// the damping actually applied, c (A(c) = A_obs + B_obs diag(c - c_nom) E_v, C(c) = C_obs + D diag(c -
/// c_nom) E_v, design_analysis.hpp), so its gain follows the damping:
///   predict   xa[k|k-1] = A(c) xa[k-1|k-1],        P[k|k-1] = A(c) P[k-1|k-1] A(c)' + Q
///   correct   K = P[k|k-1] C(c)' (C(c) P[k|k-1] C(c)' + R)^-1
///             xa[k|k] = xa[k|k-1] + K (y[k] - C(c) xa[k|k-1])
///             P[k|k]  = (I - K C(c)) P[k|k-1] (I - K C(c))' + K R K'    (Joseph form: symmetric, PSD)
/// Q: the road's changes, the damper force error and small model errors, R: the sensor noise
/// (kalman_settings.hpp). With the ER damper's force law (KalmanSettings::er_damper) c is each damper's
/// secant damping F(d, z, v) / v: at the last estimate's deflection and rate in the prediction, at the
/// predicted ones in the correction (an extended filter's evaluation of the force law, the model linear in
/// the state about it). Its stability under arbitrary switching of c rests on the uniform
/// observability of (A(c), C(c)) and the uniform controllability of (A(c), Q^1/2) over the damping box,
/// not on a common Lyapunov matrix.
/// Everything is computed in scaled coordinates xs = T^-1 xa, ys = F^-1 y (T the state scale, F the
/// noise levels), where R = I and the covariance has entries of order one.
///
/// Real time: fixed-size storage only, no allocation in update(), noexcept, a fixed amount of work per
/// step (about 40 000 multiply-adds).
#include "semiactive/model/discretisation.hpp"
#include "semiactive/model/full_car_model.hpp"
#include "semiactive/observer/augmented_model.hpp"
#include "semiactive/observer/kalman_settings.hpp"

namespace semiactive::observer {

class KalmanObserver {
 public:
  /// Throws std::invalid_argument for invalid settings, or when (A_obs, C_obs) is not detectable
  /// (for example `production` measurements with lambda = 1), with the detectability report's message.
  KalmanObserver(const model::FullCarModel& car, const model::DiscreteModel& discrete,
                 const KalmanSettings& settings);
  /// Discretises the car at ts with the measurement set.
  KalmanObserver(const model::FullCarModel& car, double ts, model::MeasurementSet set,
                 const KalmanSettings& settings);

  /// Sets the prior of the first measurement, x_hat[0|-1] = x0 (14), w_hat[0|-1] = w0 (4, m), with
  /// the covariance diag((initial_spread * state_scale)^2).
  void reset(const model::StateVector& x0, const model::CornerVector& w0) noexcept;

  /// One step, as ExtendedObserver::update: y = y[k] (8); damping_applied = c [N s/m] in force during
  /// the step that ended at k. The first call after reset only corrects. A non-finite y skips the
  /// correction (estimate and covariance = the prediction); a non-finite damping is taken as c_nom. Both
  /// make last_update_ok() false. Should the covariance ever become non-finite, it is reset to the prior.
  void update(const model::MeasurementVector& y, const model::CornerVector& damping_applied) noexcept;

  const model::StateVector& state() const noexcept { return x_; }  ///< x_hat[k|k] (14)
  const model::CornerVector& road() const noexcept { return w_; }  ///< w_hat[k|k] (4, m)
  /// [x_hat; w_hat][k|k] (18).
  const AugmentedVector& augmented_state() const noexcept { return xa_; }
  bool last_update_ok() const noexcept { return ok_; }
  /// Number of updates whose correction was skipped since reset.
  long skipped_corrections() const noexcept { return skipped_; }

  /// P[k|k] in state units (T Ps T).
  AugmentedMatrix covariance() const noexcept;
  /// P[k|k-1] of the last update in state units.
  AugmentedMatrix prior_covariance() const noexcept;
  /// P[k|k] and P[k|k-1] in the scaled coordinates xs = xa / state_scale.
  const AugmentedMatrix& scaled_covariance() const noexcept { return P_; }
  const AugmentedMatrix& scaled_prior_covariance() const noexcept { return P_prior_; }
  /// The filter gain K of the last correction in state units (T K_s F^-1, 18 x 8).
  GainMatrix filter_gain() const noexcept;

  const AugmentedModel& model() const noexcept { return model_; }
  const KalmanSettings& settings() const noexcept { return settings_; }
  /// Q in scaled coordinates (18 x 18).
  const AugmentedMatrix& scaled_process_noise() const noexcept { return Q_; }

 private:
  KalmanSettings settings_;
  AugmentedModel model_;
  // Scaled model: A_s = T^-1 A T, B_s = T^-1 B, C_s = F^-1 C T, D_s = F^-1 D, E_s = E_v T (rates).
  AugmentedMatrix A_s_;
  AugmentedInputMatrix B_s_;
  AugmentedOutputMatrix C_s_;
  FeedthroughMatrix D_s_;
  Eigen::Matrix<double, model::kCorners, kAugmentedStates> E_s_;
  AugmentedMatrix Q_;
  AugmentedVector T_, prior_variance_;
  OutputVector F_inv_;
  model::CornerVector c_nom_;
  // Working storage of update(), sized here so that the step allocates nothing.
  AugmentedMatrix A_c_, P_, P_prior_, I_KC_, work_;
  AugmentedOutputMatrix C_c_;
  Eigen::Matrix<double, kAugmentedStates, kOutputs> PCt_;
  GainMatrix K_;
  Eigen::Matrix<double, kOutputs, kAugmentedStates> K_transposed_;
  Eigen::Matrix<double, kOutputs, kOutputs> S_;
  Eigen::LLT<Eigen::Matrix<double, kOutputs, kOutputs>> S_factor_;
  Eigen::Matrix<double, model::kCorners, kAugmentedStates> K_c_;  ///< diag(c - c_nom) E_s
  AugmentedVector xs_, xs_prior_, xa_;
  OutputVector innovation_;
  model::StateVector x_;
  model::CornerVector w_, delta_;
  Eigen::Matrix<double, model::kCorners, kAugmentedStates> Z_s_;  ///< deflections of xs (the ER law)
  double er_gain_ = 1.0;  ///< the ER law's gain at its reference rate (its damping-to-duty-cycle divisor)
  /// The damping the filter models for each damper: `applied` itself, or with the ER law its secant
  /// damping at the deflection and rate of the scaled state xs.
  model::CornerVector modelled_damping(const model::CornerVector& applied,
                                       const AugmentedVector& xs) const noexcept;
  bool primed_ = false;
  bool ok_ = true;
  long skipped_ = 0;
};

}  // namespace semiactive::observer
