#include "semiactive/observer/extended_observer.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace semiactive::observer {

ExtendedObserver::ExtendedObserver(const model::FullCarModel& car, const model::DiscreteModel& discrete,
                                   const ObserverGain& gain)
    : gain_(gain), model_(augment(discrete, gain.lambda)), box_(damping_box(car)) {
  std::ostringstream why;
  if (discrete.measurements.set != gain.set) {
    why << "the gain is for measurements '" << model::to_string(gain.set) << "', the model has '"
        << model::to_string(discrete.measurements.set) << "'";
  } else if (std::abs(discrete.ts - gain.ts) > 1e-12 * std::max(1.0, gain.ts)) {
    why << "the gain is for Ts = " << gain.ts << " s, the model has Ts = " << discrete.ts << " s";
  } else if (!gain.filter_gains.empty() && (std::abs(gain.box.c_min - box_.c_min) > 1e-9 * box_.c_max ||
                                            std::abs(gain.box.c_max - box_.c_max) > 1e-9 * box_.c_max ||
                                            !gain.box.c_nom.isApprox(box_.c_nom, 1e-9))) {
    why << "the gain's damping box [" << gain.box.c_min << ", " << gain.box.c_max << "] N s/m, c_nom ["
        << gain.box.c_nom.transpose() << "] is not the car's [" << box_.c_min << ", " << box_.c_max << "], ["
        << box_.c_nom.transpose() << "]";
  } else if (gain.filter_gains.size() > static_cast<std::size_t>(kMaxScheduleGains) ||
             (gain.damping == DampingDesign::scheduled &&
              static_cast<int>(gain.filter_gains.size()) != schedule_size(gain.schedule)) ||
             (gain.damping == DampingDesign::robust && gain.filter_gains.size() > 1)) {
    why << "the gain has " << gain.filter_gains.size() << " filter gains, its design ("
        << to_string(gain.damping) << ", " << to_string(gain.schedule) << ") needs "
        << (gain.damping == DampingDesign::scheduled ? schedule_size(gain.schedule) : 1);
  } else if (!gain.L.allFinite()) {
    why << "the gain L is not finite";
  } else {
    const double spectral_radius = (model_.A - gain.L * model_.C).eigenvalues().cwiseAbs().maxCoeff();
    if (!(spectral_radius < 1.0)) {
      why << "A_obs - L C_obs is not stable with this model (spectral radius " << spectral_radius
          << "): the gain was designed for another vehicle ('" << gain.vehicle << "')?";
    }
  }
  if (!why.str().empty()) throw std::invalid_argument("ExtendedObserver: " + why.str());
  M_nominal_ = model_.A.partialPivLu().solve(gain.L);
  if (gain.filter_gains.empty()) {
    M_[0] = M_nominal_;
    gains_ = 1;
  } else {
    gains_ = static_cast<int>(gain.filter_gains.size());
    for (int g = 0; g < gains_; ++g)
      M_[static_cast<std::size_t>(g)] = gain.filter_gains[static_cast<std::size_t>(g)];
  }
  scheduled_ = gain.damping == DampingDesign::scheduled && gains_ > 1;
  for (int g = gains_; g < kMaxScheduleGains; ++g) M_[static_cast<std::size_t>(g)].setZero();
  weights_.setZero();
  weights_(0) = 1.0;
  E_ = car.deflection_map();
  const model::CornerValues c = car.parameters().nominal_damping();
  c_nom_ << c[0], c[1], c[2], c[3];
  reset(model::StateVector::Zero(), model::CornerVector::Zero());
}

ExtendedObserver::ExtendedObserver(const model::FullCarModel& car, const ObserverGain& gain)
    : ExtendedObserver(car, model::discretise(car, gain.ts, gain.set), gain) {}

void ExtendedObserver::reset(const model::StateVector& x0, const model::CornerVector& w0) noexcept {
  xa_.head<model::kStates>() = x0;
  xa_.tail<model::kRoadInputs>() = w0;
  x_ = x0;
  w_ = w0;
  u_.setZero();
  primed_ = false;
  ok_ = true;
  skipped_ = 0;
}

GainMatrix ExtendedObserver::filter_gain(const model::CornerVector& c) const noexcept {
  if (!scheduled_) return M_[0];
  ScheduleWeights w;
  schedule_weights(gain_.schedule, box_, c, w);
  GainMatrix M = GainMatrix::Zero();
  for (int g = 0; g < gains_; ++g) M += w(g) * M_[static_cast<std::size_t>(g)];
  return M;
}

void ExtendedObserver::update(const model::MeasurementVector& y,
                              const model::CornerVector& damping_applied) noexcept {
  const bool input_ok = damping_applied.allFinite();
  // u = (c - c_nom) .* rho_hat with rho_hat from the estimate at the start of the step (frozen scheduling).
  rho_.noalias() = E_ * xa_.segment<model::kPositions>(model::state::velocity);
  if (input_ok)
    delta_ = damping_applied - c_nom_;
  else
    delta_.setZero();
  if (scheduled_) schedule_weights(gain_.schedule, box_, input_ok ? damping_applied : c_nom_, weights_);
  step(y, delta_.cwiseProduct(rho_), &delta_, input_ok);
}

void ExtendedObserver::update_with_input(const model::MeasurementVector& y,
                                         const model::CornerVector& u) noexcept {
  const bool input_ok = u.allFinite();
  if (scheduled_) schedule_weights(gain_.schedule, box_, c_nom_, weights_);
  step(y, input_ok ? u : model::CornerVector::Zero().eval(), nullptr, input_ok);
}

void ExtendedObserver::step(const model::MeasurementVector& y, const model::CornerVector& u,
                            const model::CornerVector* delta, bool input_ok) noexcept {
  u_ = u;
  if (primed_) {
    prediction_.noalias() = model_.A * xa_;
    prediction_.noalias() += model_.B * u;
  } else {
    prediction_ = xa_;  // the prior set by reset() is x_hat[0|-1]
    primed_ = true;
  }
  bool corrected = false;
  if (y.allFinite()) {
    innovation_ = y;
    innovation_.noalias() -= model_.C * prediction_;
    if (delta != nullptr) {
      // The accelerometers see the damper force at the sample instant: c .* the predicted rate.
      rho_.noalias() = E_ * prediction_.segment<model::kPositions>(model::state::velocity);
      innovation_.noalias() -= model_.D * delta->cwiseProduct(rho_);
    } else {
      innovation_.noalias() -= model_.D * u;
    }
    xa_ = prediction_;
    if (scheduled_) {
      for (int g = 0; g < gains_; ++g)
        if (weights_(g) != 0.0)
          xa_.noalias() += weights_(g) * (M_[static_cast<std::size_t>(g)] * innovation_);
    } else {
      xa_.noalias() += M_[0] * innovation_;
    }
    corrected = xa_.allFinite();
  }
  if (!corrected) {
    xa_ = prediction_.allFinite() ? prediction_ : xa_;
    if (!xa_.allFinite()) xa_.setZero();
    ++skipped_;
  }
  ok_ = corrected && input_ok;
  x_ = xa_.head<model::kStates>();
  w_ = xa_.tail<model::kRoadInputs>();
}

}  // namespace semiactive::observer
