#pragma once
/// What runs on the ECU every Ts: the estimator update with the measurement, then the control law, with
/// no allocation, no exception and no lock after construction. Built from a scenario (its car, control
/// period, measurement set, estimator and the law's settings); the same object serves the C API
/// (semiactive.h) and `semiactive ecu`.
#include <memory>
#include <string>
#include <string_view>

#include "semiactive/control/controller.hpp"
#include "semiactive/model/damping_bounds.hpp"
#include "semiactive/model/discretisation.hpp"
#include "semiactive/model/full_car_model.hpp"
#include "semiactive/observer/extended_observer.hpp"
#include "semiactive/observer/kalman_observer.hpp"
#include "semiactive/sim/scenario.hpp"

namespace semiactive::ecu {

class ControlUnit {
 public:
  /// Throws std::invalid_argument when the scenario asks for the true state (an ECU has only its
  /// measurements: control.estimation must be "observer") or has a road preview sensor (not an input of
  /// the unit), for an unknown law or a bad setting, and whatever the observer's design or gain file
  /// throws. The vehicle speed starts at the scenario's.
  ControlUnit(const sim::Scenario& scenario, std::string_view controller);
  ControlUnit(const ControlUnit&) = delete;  // the law keeps pointers to car_ and discrete_
  ControlUnit& operator=(const ControlUnit&) = delete;

  /// Back to the start: estimate of a car at rest on a level road, the law's memory cleared, the last
  /// command the nominal damping. False (and the unit unchanged but for the estimate) when the law's reset
  /// failed.
  bool reset() noexcept;

  /// One period with the damping in force taken as the last command: y = y[k] (8) in the scenario's
  /// measurement set, time = t_k [s]. Returns the command to apply now.
  const control::DampingCommand& step(const model::MeasurementVector& y, double time) noexcept;
  /// The same with the damping in force measured (4, N s/m): a non-finite entry takes the last command.
  const control::DampingCommand& step(const model::MeasurementVector& y,
                                      const model::CornerVector& damping_in_force, double time) noexcept;

  /// The vehicle speed the law is told from now on [m/s]; a non-finite or negative value is ignored
  /// (false). 0 means unknown.
  bool set_speed(double speed_mps) noexcept;
  double speed() const noexcept { return speed_mps_; }  ///< [m/s]

  const model::StateVector& state() const noexcept;  ///< x_hat[k|k] (14)
  const model::CornerVector& road() const noexcept;  ///< w_hat[k|k] (4, m)
  bool estimate_ok() const noexcept;                 ///< the last update used its measurement
  const control::DampingCommand& last_command() const noexcept { return command_; }
  long steps() const noexcept { return steps_; }               ///< since reset
  long fallback_steps() const noexcept { return fallbacks_; }  ///< since reset
  const model::DampingBounds& bounds() const noexcept { return bounds_; }
  double ts() const noexcept { return discrete_.ts; }  ///< [s]
  std::string_view controller_name() const noexcept { return controller_->name(); }
  const model::FullCarModel& car() const noexcept { return car_; }

 private:
  model::FullCarModel car_;
  model::DiscreteModel discrete_;
  model::DampingBounds bounds_;
  std::unique_ptr<control::Controller> controller_;
  std::unique_ptr<observer::ExtendedObserver> gain_observer_;  ///< one of the two
  std::unique_ptr<observer::KalmanObserver> kalman_;
  control::DampingCommand command_;
  model::CornerVector applied_;
  long steps_ = 0, fallbacks_ = 0;
  double speed_mps_ = 0.0;
};

}  // namespace semiactive::ecu
