#include "semiactive/plant/full_car_plant.hpp"

#include <cmath>
#include <stdexcept>

namespace semiactive::plant {

namespace {
model::CornerVector corner_vector(const model::CornerValues& v) {
  return {v[0], v[1], v[2], v[3]};
}
}  // namespace

FullCarPlant::FullCarPlant(const model::FullCarModel& car, std::unique_ptr<damper::DamperModel> damper,
                           const road::WheelRoad& road, PlantSettings settings)
    : car_(&car), damper_(std::move(damper)), road_(&road), settings_(settings) {
  if (!(std::isfinite(settings.step) && settings.step > 0.0 && settings.step <= 0.01)) {
    throw std::invalid_argument("plant.step: must lie in (0, 0.01] s, got " + std::to_string(settings.step));
  }
  if (!damper_) throw std::invalid_argument("plant: no damper model");
  for (int c = 0; c < model::kCorners; ++c) tyre_stiffness_(c) = car.parameters().axle(c).tyre_stiffness;
  reset(0.0);
}

void FullCarPlant::reset(double t0) {
  time_ = t0;
  // Static equilibrium over the road at t0: A x + B1 w = 0 (velocities zero).
  reset(t0, car_->A().partialPivLu().solve(-car_->B1() * road()));
}

void FullCarPlant::reset(double t0, const model::StateVector& x0) {
  time_ = t0;
  damper_->reset();
  x_ = x0;
  dissipated_ = 0.0;
  road_work_ = 0.0;
}

FullCarPlant::Extended FullCarPlant::rate(double t, const Extended& s) const {
  const model::StateVector x = s.head<model::kStates>();
  const model::CornerVector w = corner_vector(road_->heights(t));
  const model::CornerVector w_rate = corner_vector(road_->rates(t));
  const model::CornerVector deflection = car_->deflection(x), deflection_rate = car_->deflection_rate(x);
  const model::CornerVector force = damper_->force(deflection, deflection_rate);
  Extended d;
  d.head<model::kStates>() = car_->undamped_A() * x + car_->B1() * w + car_->B2() * force;
  d(model::kStates) = force.dot(deflection_rate);
  // Power of the road on the tyres: contact force kt (z_r - z_us) times the road's vertical speed.
  const model::CornerVector contact = tyre_stiffness_.cwiseProduct(w - x.segment<4>(model::state::wheel_fl));
  d(model::kStates + 1) = contact.dot(w_rate);
  return d;
}

int FullCarPlant::advance(double duration, const model::CornerVector& damping_command,
                          const StepObserver& after_step) {
  const int outside = damper_->command(damping_command);
  const double ratio = duration / settings_.step;
  const long steps = std::lround(ratio);
  if (steps < 1 || std::fabs(ratio - static_cast<double>(steps)) > 1e-9 * ratio) {
    throw std::invalid_argument("plant: the control period must be a whole number of plant steps");
  }
  const double h = settings_.step;
  Extended s;
  for (long i = 0; i < steps; ++i) {
    s << x_, dissipated_, road_work_;
    const Extended k1 = rate(time_, s);
    const Extended k2 = rate(time_ + h / 2, s + h / 2 * k1);
    const Extended k3 = rate(time_ + h / 2, s + h / 2 * k2);
    const Extended k4 = rate(time_ + h, s + h * k3);
    s += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    x_ = s.head<model::kStates>();
    dissipated_ = s(model::kStates);
    road_work_ = s(model::kStates + 1);
    time_ += h;
    damper_->advance(h);
    if (after_step) after_step(*this);
  }
  return outside;
}

model::StateVector FullCarPlant::derivative() const {
  Extended s;
  s << x_, 0.0, 0.0;
  return rate(time_, s).head<model::kStates>();
}

model::CornerVector FullCarPlant::road() const {
  return corner_vector(road_->heights(time_));
}

model::CornerVector FullCarPlant::damper_force() const {
  return damper_->force(car_->deflection(x_), car_->deflection_rate(x_));
}

double FullCarPlant::energy() const {
  const auto q = x_.head<model::kPositions>();
  const auto v = x_.tail<model::kPositions>();
  const model::CornerVector w = road();
  double e = 0.5 * v.dot(car_->mass_matrix() * v);
  const model::CornerVector deflection = car_->deflection(x_);
  for (int c = 0; c < model::kCorners; ++c) {
    const double k = car_->parameters().axle(c).spring_stiffness;
    const double tyre = q(model::state::wheel_fl + c) - w(c);
    e += 0.5 * k * deflection(c) * deflection(c) + 0.5 * tyre_stiffness_(c) * tyre * tyre;
  }
  return e;
}

}  // namespace semiactive::plant
