#include "semiactive/ecu/control_unit.hpp"

#include <cmath>
#include <stdexcept>

#include "semiactive/catalogue/controller_factory.hpp"
#include "semiactive/sim/observer_estimator.hpp"

namespace semiactive::ecu {

ControlUnit::ControlUnit(const sim::Scenario& scenario, std::string_view controller)
    : car_(scenario.vehicle),
      discrete_(model::discretise(car_, scenario.ts, scenario.sensors.set)),
      bounds_(model::DampingBounds::of(scenario.vehicle)) {
  if (scenario.estimation != sim::Estimation::observer) {
    throw std::invalid_argument(
        scenario.file.string() +
        ": control.estimation: an ECU has only its measurements, it needs \"observer\" "
        "(the scenario asks for \"true-state\")");
  }
  if (scenario.preview.distance_m > 0.0) {
    throw std::invalid_argument(
        scenario.file.string() +
        ": preview: a road preview sensor is not an input of the ECU (its packets carry "
        "the eight measurements, the damping in force and the speed)");
  }
  speed_mps_ = scenario.speed_mps;
  catalogue::ControllerContext context{&car_, &discrete_, scenario.speed_mps, 0.0, 0.0};
  std::optional<io::TomlTable> settings = scenario.controller_settings(controller);
  controller_ = catalogue::make_controller(controller, context, settings ? &*settings : nullptr);
  if (scenario.observer == sim::ObserverKind::kalman) {
    kalman_ =
        std::make_unique<observer::KalmanObserver>(car_, discrete_, sim::scenario_kalman_settings(scenario));
  } else {
    gain_observer_ = std::make_unique<observer::ExtendedObserver>(
        car_, discrete_, sim::scenario_observer_gain(scenario, car_));
  }
  if (!reset()) throw std::runtime_error("controller " + std::string(controller) + ": reset failed");
}

bool ControlUnit::reset() noexcept {
  // The estimator starts from the car at rest on a level road, as the simulator's does.
  if (kalman_) kalman_->reset(model::StateVector::Zero(), model::CornerVector::Zero());
  if (gain_observer_) gain_observer_->reset(model::StateVector::Zero(), model::CornerVector::Zero());
  command_ = control::DampingCommand{};
  command_.damping = bounds_.nominal;
  applied_ = bounds_.nominal;
  steps_ = 0;
  fallbacks_ = 0;
  try {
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
  if (kalman_) kalman_->update(y, applied_);
  if (gain_observer_) gain_observer_->update(y, applied_);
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

const model::StateVector& ControlUnit::state() const noexcept {
  return kalman_ ? kalman_->state() : gain_observer_->state();
}

const model::CornerVector& ControlUnit::road() const noexcept {
  return kalman_ ? kalman_->road() : gain_observer_->road();
}

bool ControlUnit::estimate_ok() const noexcept {
  return kalman_ ? kalman_->last_update_ok() : gain_observer_->last_update_ok();
}

}  // namespace semiactive::ecu
