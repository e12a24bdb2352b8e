#include "semiactive/observer/extended_observer.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace semiactive::observer {

ExtendedObserver::ExtendedObserver(const model::FullCarModel& car, const model::DiscreteModel& discrete,
                                   const ObserverGain& gain)
    : gain_(gain), model_(augment(discrete, gain.lambda)) {
  std::ostringstream why;
  if (discrete.measurements.set != gain.set) {
    why << "the gain is for measurements '" << model::to_string(gain.set) << "', the model has '"
        << model::to_string(discrete.measurements.set) << "'";
  } else if (std::abs(discrete.ts - gain.ts) > 1e-12 * std::max(1.0, gain.ts)) {
    why << "the gain is for Ts = " << gain.ts << " s, the model has Ts = " << discrete.ts << " s";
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
  M_ = model_.A.partialPivLu().solve(gain.L);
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

void ExtendedObserver::update(const model::MeasurementVector& y,
                              const model::CornerVector& damping_applied) noexcept {
  const bool input_ok = damping_applied.allFinite();
  // u = (c - c_nom) .* rho_hat with rho_hat from the estimate at the start of the step (frozen scheduling).
  model::CornerVector rho;
  rho.noalias() = E_ * xa_.segment<model::kPositions>(model::state::velocity);
  model::CornerVector u;
  if (input_ok)
    u = (damping_applied - c_nom_).cwiseProduct(rho);
  else
    u.setZero();
  step(y, u, input_ok);
}

void ExtendedObserver::update_with_input(const model::MeasurementVector& y,
                                         const model::CornerVector& u) noexcept {
  const bool input_ok = u.allFinite();
  step(y, input_ok ? u : model::CornerVector::Zero().eval(), input_ok);
}

void ExtendedObserver::step(const model::MeasurementVector& y, const model::CornerVector& u,
                            bool input_ok) noexcept {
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
    innovation_.noalias() -= model_.D * u;
    xa_ = prediction_;
    xa_.noalias() += M_ * innovation_;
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
