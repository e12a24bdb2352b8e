#include "semiactive/control/nonlinear_prediction.hpp"

#include <cmath>
#include <stdexcept>

#include "semiactive/model/damper_law_slopes.hpp"
#include "semiactive/model/period_tangents.hpp"

namespace semiactive::control {

NonlinearPrediction::NonlinearPrediction(const model::FullCarModel& car, const model::DampingBounds& bounds,
                                         const DamperPrediction& damper, double ts, int substeps)
    : car_(&car), bounds_(bounds), damper_(damper), ts_(ts), h_(ts / substeps), substeps_(substeps) {
  if (!(std::isfinite(ts) && ts > 0.0)) throw std::invalid_argument("nonlinear prediction: ts must be > 0 s");
  if (substeps < 1 || substeps > 20)
    throw std::invalid_argument("substeps: must lie in [1, 20] (RK4 steps per control period)");
  const double tau = damper.time_constant;
  if (!(std::isfinite(tau) && tau >= 0.0))
    throw std::invalid_argument("nonlinear prediction: the valve's time constant must be finite and >= 0 s");
  if (!(bounds.c_max > bounds.c_min))
    throw std::invalid_argument("nonlinear prediction: c_max must exceed c_min");
  if (tau > 0.0) {
    decay_ = std::exp(-h_ / tau);
    period_decay_ = std::exp(-ts / tau);
    mean_weight_ = tau / h_ * (1.0 - decay_);
  }
  const model::CornerValues load = car.parameters().static_tyre_load();
  for (int c = 0; c < model::kCorners; ++c) {
    static_load_(c) = load[c];
    tyre_stiffness_(c) = car.parameters().axle(c).tyre_stiffness;
  }
  deflection_.setZero();
  deflection_rate_.setZero();
  deflection_.leftCols<model::kPositions>() = car.deflection_map();
  deflection_rate_.rightCols<model::kPositions>() = car.deflection_map();
}

void NonlinearPrediction::target(const model::CornerVector& u, model::CornerVector& sigma,
                                 model::CornerVector& slope) const noexcept {
  const model::ErDamperLaw* er = damper_.law == DamperForceLaw::er ? &damper_.er : nullptr;
  for (int c = 0; c < model::kCorners; ++c) {
    const model::ValueAndSlope t = model::valve_target(u(c), bounds_.c_min, bounds_.c_max, er);
    sigma(c) = t.value;
    slope(c) = t.slope;
  }
}

model::CornerVector NonlinearPrediction::valve_target(const model::CornerVector& u) const noexcept {
  model::CornerVector sigma, slope;
  target(u, sigma, slope);
  return sigma;
}

model::CornerVector NonlinearPrediction::advance_valve(const model::CornerVector& s,
                                                       const model::CornerVector& u) const noexcept {
  const model::CornerVector sigma = valve_target(u);
  if (damper_.time_constant == 0.0) return sigma;
  return sigma + period_decay_ * (s - sigma);
}

model::StateVector NonlinearPrediction::rate(const model::CornerVector& w, const model::StateVector& x,
                                             const model::CornerVector& s, CarJacobian* fx,
                                             ValveJacobian* fs) const noexcept {
  const model::CornerVector z = car_->deflection(x), v = car_->deflection_rate(x);
  model::CornerVector force, dz, dv, ds;
  model::damper_force_slopes(damper_.law == DamperForceLaw::er ? &damper_.er : nullptr, s, z, v, force, dz,
                             dv, ds);
  if (fx != nullptr) {
    const auto b2 = car_->B2().bottomRows<model::kPositions>();
    *fx = car_->undamped_A().bottomRows<model::kPositions>() +
          b2.lazyProduct(dz.asDiagonal() * deflection_ + dv.asDiagonal() * deflection_rate_);
    *fs = b2 * ds.asDiagonal();
  }
  return car_->undamped_A() * x + car_->B1() * w + car_->B2() * force;
}

void NonlinearPrediction::period(const PredictionState& X, const model::CornerVector& u,
                                 const model::CornerVector& w0, const model::CornerVector& w1,
                                 PredictionState& next, PeriodResiduals& residuals,
                                 PeriodDerivatives* derivatives) const noexcept {
  constexpr int nv = kPredictionStates + model::kCorners;  // [X; u]
  using Tangent = Eigen::Matrix<double, model::kStates, nv>;
  using ValveTangent = Eigen::Matrix<double, model::kCorners, nv>;
  const bool lag = damper_.time_constant > 0.0, derive = derivatives != nullptr;
  model::CornerVector sigma, slope;
  target(u, sigma, slope);
  model::StateVector x = X.head<model::kStates>();
  model::CornerVector s = lag ? model::CornerVector(X.tail<model::kCorners>()) : sigma;
  Tangent G, K1, K2, K3, K4;
  ValveTangent S, T, M;
  CarJacobian Fx;
  ValveJacobian Fs;
  CarJacobian* fx = derive ? &Fx : nullptr;
  ValveJacobian* fs = derive ? &Fs : nullptr;
  if (derive) model::seed_period_tangents(slope, lag, G, S, T);
  const double h = h_;
  for (int j = 0; j < substeps_; ++j) {
    const double t0 = static_cast<double>(j) / substeps_, t1 = static_cast<double>(j + 1) / substeps_;
    const model::CornerVector wa = w0 + t0 * (w1 - w0), wb = w0 + t1 * (w1 - w0), wm = 0.5 * (wa + wb);
    // The valve state's mean over the substep, held while the car is integrated.
    const model::CornerVector sm = lag ? model::CornerVector(sigma + mean_weight_ * (s - sigma)) : sigma;
    if (derive) M = lag ? ValveTangent(T + mean_weight_ * (S - T)) : T;
    // Each stage's tangent: velocities' rows from the tangent it is evaluated at, accelerations' from
    // the Jacobians (coefficient-wise products: small fixed sizes).
    const auto stage = [&](Tangent& K, const Tangent& at) {
      K.topRows<model::kPositions>() = at.bottomRows<model::kPositions>();
      K.bottomRows<model::kPositions>() = Fx.lazyProduct(at) + Fs.lazyProduct(M);
    };
    const model::StateVector k1 = rate(wa, x, sm, fx, fs);
    if (derive) stage(K1, G);
    const model::StateVector k2 = rate(wm, x + h / 2 * k1, sm, fx, fs);
    if (derive) stage(K2, G + h / 2 * K1);
    const model::StateVector k3 = rate(wm, x + h / 2 * k2, sm, fx, fs);
    if (derive) stage(K3, G + h / 2 * K2);
    const model::StateVector k4 = rate(wb, x + h * k3, sm, fx, fs);
    if (derive) {
      stage(K4, G + h * K3);
      G += h / 6 * (K1 + 2 * K2 + 2 * K3 + K4);
    }
    x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    if (lag) {
      s = sigma + decay_ * (s - sigma);
      if (derive) S = T + decay_ * (S - T);
    }
  }
  next.head<model::kStates>() = x;
  next.tail<model::kCorners>() = s;
  // The residuals at the period's end, with the valve state then.
  const int a = model::state::velocity + model::state::heave;
  const model::StateVector d = rate(w1, x, s, fx, fs);
  residuals(0) = d(a);
  for (int c = 0; c < model::kCorners; ++c)
    residuals(1 + c) = tyre_stiffness_(c) * (w1(c) - x(model::state::wheel_fl + c));
  if (derive) {
    // Coefficient-wise products: GCC 12 warns falsely in Eigen's AVX-512 row-major GEMV kernel.
    const int heave = model::state::heave;
    derivatives->output.row(0) = Fx.row(heave).lazyProduct(G) + Fs.row(heave).lazyProduct(S);
    for (int c = 0; c < model::kCorners; ++c)
      derivatives->output.row(1 + c) = -tyre_stiffness_(c) * G.row(model::state::wheel_fl + c);
    derivatives->A.topRows<model::kStates>() = G.leftCols<kPredictionStates>();
    derivatives->A.bottomRows<model::kCorners>() = S.leftCols<kPredictionStates>();
    derivatives->B.topRows<model::kStates>() = G.rightCols<model::kCorners>();
    derivatives->B.bottomRows<model::kCorners>() = S.rightCols<model::kCorners>();
  }
}

}  // namespace semiactive::control
