#pragma once
/// The online extended observer: estimates the car's state and the road under the wheels every Ts.
///
/// The gain file holds the slides' predictor gain L and, for robust and scheduled designs, the filter
/// gains M_g of M(c) (gain_schedule.hpp); a nominal gain runs with M = A_obs^-1 L. At each step, with c
/// the damping in force during the step that ended at k (also when y[k] was sampled):
///   predict   xa[k|k-1] = A_obs xa[k-1|k-1] + B_obs u,    u = (c - c_nom) .* rho_hat[k-1|k-1]
///   correct   xa[k|k]   = xa[k|k-1] + M(c) (y[k] - C_obs xa[k|k-1] - D (c - c_nom) .* rho_hat[k|k-1])
/// (the feedthrough uses the predicted deflection rate: the accelerometers see the force at the sample
/// instant). On the LPV model at c the filtered error obeys e[k|k] = (I - M(c) C(c)) A(c) e[k-1|k-1],
/// the matrix the robust and scheduled designs place in the disk at every vertex with one Lyapunov
/// matrix (so also under arbitrary switching between the vertices). With c = c_nom this is the slides'
/// predictor recursion xa[k+1|k] = A_obs xa[k|k-1] + B_obs u + L (y[k] - y_hat[k]) with L = A_obs M.
#include <array>

#include "semiactive/model/discretisation.hpp"
#include "semiactive/model/full_car_model.hpp"
#include "semiactive/observer/augmented_model.hpp"
#include "semiactive/observer/gain_schedule.hpp"
#include "semiactive/observer/observer_gain.hpp"

namespace semiactive::observer {

class ExtendedObserver {
 public:
  /// Throws std::invalid_argument when the gain was designed for another measurement set, sampling
  /// period or road model than `discrete`, for another damping box than the car's (filter gains), or when
  /// A_obs - L C_obs is not Schur stable with this model (a gain of another vehicle, say).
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
  /// The filter gain at c_nom (18 x 8): A_obs^-1 L.
  const GainMatrix& filter_gain() const noexcept { return M_nominal_; }
  /// The filter gain the update uses at damping c (interpolated for a scheduled gain).
  GainMatrix filter_gain(const model::CornerVector& c) const noexcept;
  /// Number of filter gains interpolated online: 1 (nominal, robust), 5 or 16 (scheduled).
  int gain_count() const noexcept { return gains_; }

 private:
  void step(const model::MeasurementVector& y, const model::CornerVector& u, const model::CornerVector* delta,
            bool input_ok) noexcept;

  ObserverGain gain_;
  AugmentedModel model_;
  std::array<GainMatrix, kMaxScheduleGains> M_;  ///< filter gains M_g (the first gains_)
  GainMatrix M_nominal_;
  int gains_ = 1;
  bool scheduled_ = false;
  DampingBox box_;
  ScheduleWeights weights_;
  model::DeflectionMap E_;     ///< 4 x 7, q -> deflection
  model::CornerVector c_nom_;  ///< [N s/m]
  AugmentedVector xa_, prediction_;
  OutputVector innovation_;
  model::StateVector x_;
  model::CornerVector w_, u_, delta_, rho_;
  bool primed_ = false;
  bool ok_ = true;
  long skipped_ = 0;
};

}  // namespace semiactive::observer
