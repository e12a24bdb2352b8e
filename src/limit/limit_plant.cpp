#include "semiactive/limit/limit_plant.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "semiactive/model/damper_law_slopes.hpp"
#include "semiactive/model/period_tangents.hpp"

namespace semiactive::limit {

namespace {
model::CornerVector corner_vector(const model::CornerValues& v) {
  return {v[0], v[1], v[2], v[3]};
}
}  // namespace

LimitPlant::LimitPlant(const model::FullCarModel& car, const road::WheelRoad& road,
                       const plant::PlantSettings& plant, const LimitDamperSettings& damper, double ts)
    : car_(&car), road_(&road), damper_(damper), ts_(ts), h_(plant.step) {
  if (!(std::isfinite(h_) && h_ > 0.0 && h_ <= 0.01))
    throw std::invalid_argument("limit: plant.step: must lie in (0, 0.01] s, got " + std::to_string(h_));
  const double ratio = ts / h_;
  steps_ = static_cast<int>(std::lround(ratio));
  if (!(std::isfinite(ts) && steps_ >= 1 && std::fabs(ratio - steps_) <= 1e-9 * ratio))
    throw std::invalid_argument("limit: control.ts: must be a whole number of plant steps");
  if (!(std::isfinite(damper.time_constant) && damper.time_constant >= 0.0))
    throw std::invalid_argument("limit: damper.time_constant: must be finite and >= 0 s");
  if (!(damper.bounds.c_max > damper.bounds.c_min))
    throw std::invalid_argument("limit: damper: c_max must exceed c_min");
  blend_ = damper.time_constant > 0.0 ? 1.0 - std::exp(-h_ / damper.time_constant) : 1.0;
  const model::CornerValues load = car.parameters().static_tyre_load();
  for (int c = 0; c < model::kCorners; ++c) {
    tyres_[static_cast<std::size_t>(c)] = {car.parameters().axle(c).tyre_stiffness, load[c],
                                           plant.tyre_contact};
    unsprung_mass_(c) = car.parameters().axle(c).unsprung_mass;
    static_load_(c) = load[c];
  }
  stop_ = plant::BumpStop::of(car.parameters());
  if (!plant.bump_stops) stop_.stiffness = 0.0;
  deflection_.setZero();
  deflection_rate_.setZero();
  deflection_.leftCols<model::kPositions>() = car.deflection_map();
  deflection_rate_.rightCols<model::kPositions>() = car.deflection_map();
}

model::CornerVector LimitPlant::road(double t) const {
  return corner_vector(road_->heights(t));
}

PeriodState LimitPlant::initial_state() const {
  PeriodState X;
  X.head<model::kStates>() = car_->A().partialPivLu().solve(-car_->B1() * road(0.0));
  model::CornerVector sigma, slope;
  target(damper_.bounds.nominal, sigma, slope);
  X.tail<model::kCorners>() = sigma;
  return X;
}

void LimitPlant::target(const model::CornerVector& u, model::CornerVector& sigma,
                        model::CornerVector& slope) const {
  const model::DampingBounds& b = damper_.bounds;
  const model::ErDamperLaw* er = damper_.kind == LimitDamper::er ? &damper_.er : nullptr;
  for (int c = 0; c < model::kCorners; ++c) {
    const model::ValueAndSlope t = model::valve_target(u(c), b.c_min, b.c_max, er);
    sigma(c) = t.value;
    slope(c) = t.slope;
  }
}

void LimitPlant::damper_force(const model::CornerVector& z, const model::CornerVector& v,
                              const model::CornerVector& s, model::CornerVector& F, model::CornerVector& dz,
                              model::CornerVector& dv, model::CornerVector& ds) const {
  model::damper_force_slopes(damper_.kind == LimitDamper::er ? &damper_.er : nullptr, s, z, v, F, dz, dv, ds);
}

model::StateVector LimitPlant::rate(const model::CornerVector& w, const model::StateVector& x,
                                    const model::CornerVector& s, Jacobian14* Fx, JacobianS* Fs) const {
  // The same operations as plant::FullCarPlant::rate, so that both integrate the same numbers.
  const model::CornerVector deflection = car_->deflection(x), deflection_rate = car_->deflection_rate(x);
  model::CornerVector force, dz, dv, ds;
  damper_force(deflection, deflection_rate, s, force, dz, dv, ds);
  model::CornerVector suspension = force, contact;
  std::array<bool, model::kCorners> airborne{};
  for (int c = 0; c < model::kCorners; ++c) {
    suspension(c) += stop_.force(deflection(c));
    const plant::TyreContact& tyre = tyres_[static_cast<std::size_t>(c)];
    const double compression = w(c) - x(model::state::wheel_fl + c);
    contact(c) = tyre.force(compression);
    airborne[static_cast<std::size_t>(c)] = tyre.enabled && tyre.stiffness * compression < -tyre.static_load;
  }
  model::StateVector d = car_->undamped_A() * x + car_->B1() * w + car_->B2() * suspension;
  for (int c = 0; c < model::kCorners; ++c) {
    const double linear = car_->parameters().axle(c).tyre_stiffness * (w(c) - x(model::state::wheel_fl + c));
    d(model::state::velocity + model::state::wheel_fl + c) += (contact(c) - linear) / unsprung_mass_(c);
  }
  if (Fx != nullptr) {
    model::CornerVector stiffness = dz;  // d(suspension force)/d(deflection): damper and stop
    for (int c = 0; c < model::kCorners; ++c) {
      const double e = stop_.penetration(deflection(c));
      if (e > 0.0) stiffness(c) += stop_.stiffness * (1.0 + 2.0 * e / stop_.progression);
    }
    *Fx = car_->undamped_A() +
          car_->B2() * (stiffness.asDiagonal() * deflection_ + dv.asDiagonal() * deflection_rate_);
    for (int c = 0; c < model::kCorners; ++c) {
      // A wheel in the air: the linear tyre's pull is taken back, kt / m_us on its own height.
      if (airborne[static_cast<std::size_t>(c)])
        (*Fx)(model::state::velocity + model::state::wheel_fl + c, model::state::wheel_fl + c) +=
            car_->parameters().axle(c).tyre_stiffness / unsprung_mass_(c);
    }
  }
  if (Fs != nullptr) *Fs = car_->B2() * ds.asDiagonal();
  return d;
}

void LimitPlant::period(double& t, const PeriodState& X, const model::CornerVector& u, PeriodState& next,
                        PeriodSamples& samples, PeriodJacobian* jacobian) const {
  using Tangent = Eigen::Matrix<double, model::kStates, kPeriodVariables>;    // dx / d[X; u]
  using TangentS = Eigen::Matrix<double, model::kCorners, kPeriodVariables>;  // ds / d[X; u]
  model::CornerVector sigma, slope;
  target(u, sigma, slope);
  const bool lag = damper_.time_constant > 0.0;
  model::StateVector x = X.head<model::kStates>();
  model::CornerVector s = lag ? model::CornerVector(X.tail<model::kCorners>()) : sigma;
  samples.resize(steps_, kSampleValues);
  const bool derive = jacobian != nullptr;
  Tangent G, K1, K2, K3, K4;
  TangentS S, T;
  Jacobian14 Fx;
  JacobianS Fs;
  if (derive) {
    jacobian->samples.resize(static_cast<Eigen::Index>(kSampleValues) * steps_, kPeriodVariables);
    model::seed_period_tangents(slope, lag, G, S, T);
  }
  const double h = h_;
  for (int j = 0; j < steps_; ++j) {
    const model::CornerVector w0 = road(t), w_half = road(t + h / 2), w1 = road(t + h);
    Jacobian14* fx = derive ? &Fx : nullptr;
    JacobianS* fs = derive ? &Fs : nullptr;
    const model::StateVector k1 = rate(w0, x, s, fx, fs);
    if (derive) K1 = Fx * G + Fs * S;
    constexpr int a = model::state::velocity + model::state::heave;
    const Eigen::Index row = static_cast<Eigen::Index>(kSampleValues) * j;
    samples(j, 0) = k1(a);
    if (derive) jacobian->samples.row(row) = K1.row(a);
    const model::StateVector k2 = rate(w_half, x + h / 2 * k1, s, fx, fs);
    if (derive) K2 = Fx * (G + h / 2 * K1) + Fs * S;
    const model::StateVector k3 = rate(w_half, x + h / 2 * k2, s, fx, fs);
    if (derive) K3 = Fx * (G + h / 2 * K2) + Fs * S;
    const model::StateVector k4 = rate(w1, x + h * k3, s, fx, fs);
    if (derive) {
      K4 = Fx * (G + h * K3) + Fs * S;
      G += h / 6 * (K1 + 2 * K2 + 2 * K3 + K4);
    }
    x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    t += h;
    // The samples at the end of the step, with the damper state that acted over it (the valve moves on
    // after the step, as in the plant's log rows).
    const model::CornerVector w = road(t);
    const model::StateVector d = rate(w, x, s, fx, fs);
    samples(j, 1) = d(a);
    for (int c = 0; c < model::kCorners; ++c)
      samples(j, 2 + c) = tyres_[static_cast<std::size_t>(c)].force(w(c) - x(model::state::wheel_fl + c));
    if (derive) {
      // Coefficient-wise products: GCC 12 warns falsely in Eigen's AVX-512 row-major GEMV kernel.
      jacobian->samples.row(row + 1) = Fx.row(a).lazyProduct(G) + Fs.row(a).lazyProduct(S);
      for (int c = 0; c < model::kCorners; ++c) {
        const plant::TyreContact& tyre = tyres_[static_cast<std::size_t>(c)];
        const bool on_ground =
            !tyre.enabled || tyre.stiffness * (w(c) - x(model::state::wheel_fl + c)) >= -tyre.static_load;
        if (on_ground) {
          jacobian->samples.row(row + 2 + c) = -tyre.stiffness * G.row(model::state::wheel_fl + c);
        } else {
          jacobian->samples.row(row + 2 + c).setZero();
        }
      }
    }
    if (lag) {
      s += blend_ * (sigma - s);
      if (derive) S += blend_ * (T - S);
    }
  }
  next.head<model::kStates>() = x;
  next.tail<model::kCorners>() = s;
  if (derive) {
    jacobian->A.topRows<model::kStates>() = G.leftCols<kPeriodStates>();
    jacobian->A.bottomRows<model::kCorners>() = S.leftCols<kPeriodStates>();
    jacobian->B.topRows<model::kStates>() = G.rightCols<kCommands>();
    jacobian->B.bottomRows<model::kCorners>() = S.rightCols<kCommands>();
  }
}

}  // namespace semiactive::limit
