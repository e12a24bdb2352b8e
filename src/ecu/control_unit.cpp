#include "semiactive/ecu/control_unit.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace semiactive::ecu {

namespace {

double checked_period(double ts) {
  if (!(std::isfinite(ts) && ts > 0.0))
    throw std::invalid_argument("control unit: the control period must be > 0 [s], got " +
                                std::to_string(ts));
  return ts;
}

}  // namespace

ControlUnit::ControlUnit(const model::VehicleParameters& vehicle, double ts,
                         model::MeasurementSet measurements, const EstimatorFactory& make_estimator,
                         const LawFactory& make_law, double speed_mps)
    : car_(vehicle),
      discrete_(model::discretise(car_, checked_period(ts), measurements)),
      bounds_(model::DampingBounds::of(vehicle)) {
  if (!(std::isfinite(speed_mps) && speed_mps >= 0.0))
    throw std::invalid_argument("control unit: the speed must be finite and >= 0 [m/s], got " +
                                std::to_string(speed_mps));
  speed_mps_ = speed_mps;
  estimator_ = make_estimator(car_, discrete_);
  if (!estimator_) throw std::invalid_argument("control unit: the estimator factory built no estimator");
  controller_ = make_law(car_, discrete_);
  if (!controller_) throw std::invalid_argument("control unit: the law factory built no law");
  if (!reset()) throw std::runtime_error("controller " + std::string(controller_->name()) + ": reset failed");
}

bool ControlUnit::reset() noexcept {
  command_ = control::DampingCommand{};
  command_.damping = bounds_.nominal;
  applied_ = bounds_.nominal;
  steps_ = 0;
  fallbacks_ = 0;
  try {
    // The estimator starts from the car at rest on a level road, as the simulator's does.
    estimator_->reset(model::StateVector::Zero(), model::CornerVector::Zero());
    controller_->reset();
  } catch (...) {
    return false;
  }
  return true;
}

const control::DampingCommand& ControlUnit::step(const model::MeasurementVector& y, double time) noexcept {
  return step(y, command_.damping, time);
}

const control::DampingCommand& ControlUnit::step(const model::MeasurementVector& y,
                                                 const model::CornerVector& damping_in_force,
                                                 double time) noexcept {
  for (int c = 0; c < model::kCorners; ++c)
    applied_(c) = std::isfinite(damping_in_force(c)) ? damping_in_force(c) : command_.damping(c);
  estimator_->update(y, applied_, time);
  control::ControllerInput input;
  input.time = time;
  input.measurement = &y;
  input.state = &state();
  input.road = &road();
  input.speed_mps = speed_mps_;
  command_ = controller_->compute(input);
  // The law's contract is a finite admissible command; the unit enforces it before it leaves the ECU.
  if (!bounds_.clamp(command_.damping)) command_.fallback = true;
  ++steps_;
  if (command_.fallback) ++fallbacks_;
  return command_;
}

bool ControlUnit::set_speed(double speed_mps) noexcept {
  if (!(std::isfinite(speed_mps) && speed_mps >= 0.0)) return false;
  speed_mps_ = speed_mps;
  return true;
}

}  // namespace semiactive::ecu
