#include "semiactive/observer/kalman_observer.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "semiactive/observer/design_analysis.hpp"
#include "semiactive/observer/detectability.hpp"
#include "semiactive/observer/gain_schedule.hpp"

namespace semiactive::observer {

namespace {
/// Makes M exactly symmetric (rounding in the products leaves it slightly off).
void symmetrise(AugmentedMatrix& M) noexcept {
  for (int i = 0; i < kAugmentedStates; ++i) {
    for (int j = i + 1; j < kAugmentedStates; ++j) {
      const double mean = 0.5 * (M(i, j) + M(j, i));
      M(i, j) = mean;
      M(j, i) = mean;
    }
  }
}
}  // namespace

KalmanObserver::KalmanObserver(const model::FullCarModel& car, const model::DiscreteModel& discrete,
                               const KalmanSettings& settings)
    : settings_(settings) {
  settings_.validate();
  model_ = augment(discrete, settings_.lambda);
  const OutputVector F = noise_levels(settings_);
  // The filter's covariance is bounded only if every mode on or outside the unit circle is observable.
  const DetectabilityReport report = check_detectability(model_, 0.0, 1.0, settings_.state_scale, F);
  if (!report.detectable) throw std::invalid_argument("Kalman observer refused: " + report.message);

  T_ = settings_.state_scale;
  F_inv_ = F.cwiseInverse();
  A_s_ = T_.cwiseInverse().asDiagonal() * model_.A * T_.asDiagonal();
  B_s_ = T_.cwiseInverse().asDiagonal() * model_.B;
  C_s_ = F_inv_.asDiagonal() * model_.C * T_.asDiagonal();
  D_s_ = F_inv_.asDiagonal() * model_.D;
  E_s_ = deflection_rate_map(car) * T_.asDiagonal();
  Z_s_.setZero();
  Z_s_.leftCols<model::kPositions>() = car.deflection_map();
  Z_s_ = Z_s_ * T_.asDiagonal();
  if (settings_.er_damper) er_gain_ = settings_.er_damper->gain_at_reference();
  c_nom_ = damping_box(car).c_nom;

  // Q in scaled units: the car's states state_noise^2, the road (road_noise / its scale)^2, and the
  // damper force error through B_s.
  AugmentedVector q;
  q.head<model::kStates>().setConstant(settings_.state_noise * settings_.state_noise);
  q.tail<model::kRoadInputs>() =
      (settings_.road_noise * T_.tail<model::kRoadInputs>().cwiseInverse()).array().square().matrix();
  Q_ = q.asDiagonal();
  Q_ += settings_.force_noise * settings_.force_noise * B_s_ * B_s_.transpose();
  symmetrise(Q_);
  prior_variance_.setConstant(settings_.initial_spread * settings_.initial_spread);
  reset(model::StateVector::Zero(), model::CornerVector::Zero());
}

KalmanObserver::KalmanObserver(const model::FullCarModel& car, double ts, model::MeasurementSet set,
                               const KalmanSettings& settings)
    : KalmanObserver(car, model::discretise(car, ts, set), settings) {}

void KalmanObserver::reset(const model::StateVector& x0, const model::CornerVector& w0) noexcept {
  xa_.head<model::kStates>() = x0;
  xa_.tail<model::kRoadInputs>() = w0;
  xs_ = xa_.cwiseQuotient(T_);
  xs_prior_ = xs_;
  P_ = prior_variance_.asDiagonal();
  P_prior_ = P_;
  K_.setZero();
  x_ = x0;
  w_ = w0;
  primed_ = false;
  ok_ = true;
  skipped_ = 0;
}

model::CornerVector KalmanObserver::modelled_damping(const model::CornerVector& applied,
                                                     const AugmentedVector& xs) const noexcept {
  if (!settings_.er_damper) return applied;
  const model::ErDamperLaw& law = *settings_.er_damper;
  const model::CornerVector z = Z_s_ * xs, v = E_s_ * xs;
  model::CornerVector c;
  for (int i = 0; i < model::kCorners; ++i) {
    const double duty = std::clamp((applied(i) - law.c0) / er_gain_, 0.0, 1.0);
    // Near v = 0 the secant is the tangent: dF/dv = c0 + d fc c1 / cosh^2(c1 v + k1 z).
    constexpr double kRestRate = 1e-4;  // m/s
    if (std::abs(v(i)) > kRestRate) {
      c(i) = law.force(duty, z(i), v(i)) / v(i);
    } else {
      const double t = std::cosh(law.c1 * v(i) + law.k1 * z(i));
      c(i) = law.c0 + duty * law.fc * law.c1 / (t * t);
    }
  }
  return c;
}

void KalmanObserver::update(const model::MeasurementVector& y,
                            const model::CornerVector& damping_applied) noexcept {
  const bool input_ok = damping_applied.allFinite();
  const model::CornerVector applied = input_ok ? damping_applied : c_nom_;
  // The model at the applied damping: u = (c - c_nom) .* rho, rho = E_v xa, so A(c) = A + B diag(delta) E_v.
  delta_ = modelled_damping(applied, xs_) - c_nom_;
  K_c_.noalias() = delta_.asDiagonal() * E_s_;

  if (primed_) {
    A_c_ = A_s_;
    A_c_.noalias() += B_s_ * K_c_;
    xs_prior_.noalias() = A_c_ * xs_;
    work_.noalias() = A_c_ * P_;
    P_prior_.noalias() = work_ * A_c_.transpose();
    P_prior_ += Q_;
    symmetrise(P_prior_);
    if (!P_prior_.allFinite()) P_prior_ = prior_variance_.asDiagonal();  // never seen; start afresh
  } else {
    xs_prior_ = xs_;  // the prior set by reset() is xa[0|-1], P[0|-1]
    P_prior_ = P_;
    primed_ = true;
  }

  bool corrected = false;
  if (y.allFinite()) {
    // The accelerometers see the damper force at the sample instant: C(c) with the predicted rate.
    if (settings_.er_damper) {
      delta_ = modelled_damping(applied, xs_prior_) - c_nom_;
      K_c_.noalias() = delta_.asDiagonal() * E_s_;
    }
    C_c_ = C_s_;
    C_c_.noalias() += D_s_ * K_c_;
    innovation_ = F_inv_.cwiseProduct(y);
    innovation_.noalias() -= C_c_ * xs_prior_;
    PCt_.noalias() = P_prior_ * C_c_.transpose();
    S_.noalias() = C_c_ * PCt_;
    S_.diagonal().array() += 1.0;  // R = I in scaled units
    S_factor_.compute(S_);
    if (S_factor_.info() == Eigen::Success) {
      K_transposed_ = S_factor_.solve(PCt_.transpose());
      K_ = K_transposed_.transpose();
      xs_ = xs_prior_;
      xs_.noalias() += K_ * innovation_;
      // Joseph form: symmetric and positive semidefinite for any K, whatever the rounding.
      I_KC_.setIdentity();
      I_KC_.noalias() -= K_ * C_c_;
      work_.noalias() = I_KC_ * P_prior_;
      P_.noalias() = work_ * I_KC_.transpose();
      P_.noalias() += K_ * K_.transpose();
      symmetrise(P_);
      corrected = xs_.allFinite() && P_.allFinite();
    }
  }
  if (!corrected) {
    if (xs_prior_.allFinite())
      xs_ = xs_prior_;
    else if (!xs_.allFinite())
      xs_.setZero();
    P_ = P_prior_;
    ++skipped_;
  }
  ok_ = corrected && input_ok;
  xa_ = T_.cwiseProduct(xs_);
  x_ = xa_.head<model::kStates>();
  w_ = xa_.tail<model::kRoadInputs>();
}

AugmentedMatrix KalmanObserver::covariance() const noexcept {
  return T_.asDiagonal() * P_ * T_.asDiagonal();
}

AugmentedMatrix KalmanObserver::prior_covariance() const noexcept {
  return T_.asDiagonal() * P_prior_ * T_.asDiagonal();
}

GainMatrix KalmanObserver::filter_gain() const noexcept {
  return T_.asDiagonal() * K_ * F_inv_.asDiagonal();
}

}  // namespace semiactive::observer
