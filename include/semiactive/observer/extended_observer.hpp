#pragma once
/// The online extended observer: estimates the car's state and the road under the wheels every Ts.
///
/// The gain L is the slides' predictor gain; the observer runs the equivalent filtered form with
/// M = A_obs^-1 L (A_obs is invertible for lambda > 0), which gives the same predictions and lets the
/// controller at step k use y[k]:
///   predict   xa[k|k-1] = A_obs xa[k-1|k-1] + B_obs u[k-1]
///   correct   xa[k|k]   = xa[k|k-1] + M (y[k] - C_obs xa[k|k-1] - D u[k-1])
/// so xa[k+1|k] = A_obs xa[k|k-1] + B_obs u + L (y[k] - y_hat[k]) exactly as in the slides, and the
/// filtered error obeys e[k|k] = (I - M C_obs) A_obs e[k-1|k-1], with the poles of A_obs - L C_obs.
/// The model input is formed inside: u = (c - c_nom) .* rho_hat, rho_hat = E q_dot_hat the estimated
/// deflection rate (the LPV form F_d = c_nom z_def_dot + u of the notes).
#include "semiactive/model/discretisation.hpp"
#include "semiactive/model/full_car_model.hpp"
#include "semiactive/observer/augmented_model.hpp"
#include "semiactive/observer/observer_gain.hpp"

namespace semiactive::observer {

class ExtendedObserver {
 public:
  /// Throws std::invalid_argument when the gain was designed for another measurement set, sampling
  /// period or road model than `discrete`, or when A_obs - L C_obs is not Schur stable with this model
  /// (a gain of another vehicle, say).
  ExtendedObserver(const model::FullCarModel& car, const model::DiscreteModel& discrete,
                   const ObserverGain& gain);
  /// Discretises the car at the gain's ts and measurement set.
  ExtendedObserver(const model::FullCarModel& car, const ObserverGain& gain);

  /// Sets the prior for the first measurement: x_hat[0|-1] = x0 (14), w_hat[0|-1] = w0 (4, m).
  void reset(const model::StateVector& x0, const model::CornerVector& w0) noexcept;

  /// One step: y = y[k] just measured (8); damping_applied = the damping c [N s/m] per corner in force
  /// during the step that ended at k (the previous command). The first call after reset only corrects.
  /// A non-finite y skips the correction (the estimate is the prediction); non-finite damping is
  /// taken as c_nom. Both make last_update_ok() false.
  void update(const model::MeasurementVector& y, const model::CornerVector& damping_applied) noexcept;

  /// The same step with the model input u = damper force beyond c_nom z_def_dot given directly (4, N):
  /// the linear observer of the slides, for tests and callers that know u.
  void update_with_input(const model::MeasurementVector& y, const model::CornerVector& u) noexcept;

  const model::StateVector& state() const noexcept { return x_; }          ///< x_hat[k|k] (14)
  const model::CornerVector& road() const noexcept { return w_; }          ///< w_hat[k|k] (4, m)
  const AugmentedVector& augmented_state() const noexcept { return xa_; }  ///< [x_hat; w_hat] (18)
  /// The input the last update used (4, N).
  const model::CornerVector& last_input() const noexcept { return u_; }
  /// False when the last update had a non-finite measurement or damping.
  bool last_update_ok() const noexcept { return ok_; }
  /// Number of updates whose correction was skipped since reset.
  long skipped_corrections() const noexcept { return skipped_; }

  const ObserverGain& gain() const noexcept { return gain_; }
  const AugmentedModel& model() const noexcept { return model_; }
  const GainMatrix& filter_gain() const noexcept { return M_; }  ///< M = A_obs^-1 L (18 x 8)

 private:
  void step(const model::MeasurementVector& y, const model::CornerVector& u, bool input_ok) noexcept;

  ObserverGain gain_;
  AugmentedModel model_;
  GainMatrix M_;
  model::DeflectionMap E_;     ///< 4 x 7, q -> deflection
  model::CornerVector c_nom_;  ///< [N s/m]
  AugmentedVector xa_, prediction_;
  OutputVector innovation_;
  model::StateVector x_;
  model::CornerVector w_, u_;
  bool primed_ = false;
  bool ok_ = true;
  long skipped_ = 0;
};

}  // namespace semiactive::observer
