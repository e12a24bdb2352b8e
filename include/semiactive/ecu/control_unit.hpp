#pragma once
/// What runs on the ECU every Ts: the estimator update with the measurement, then the control law, with
/// no allocation, no exception and no lock after construction. Built from the real-time core's types only
/// (the car, the control period, the measurement set, an estimator and a law); the configuration that
/// names them is read a layer up (control_setup::make_control_unit). The same object serves the C API
/// (semiactive.h) and `semiactive ecu`.
#include <functional>
#include <memory>
#include <string_view>

#include "semiactive/control/controller.hpp"
#include "semiactive/model/damping_bounds.hpp"
#include "semiactive/model/discretisation.hpp"
#include "semiactive/model/full_car_model.hpp"
#include "semiactive/model/vehicle_parameters.hpp"
#include "semiactive/observer/state_estimator.hpp"

namespace semiactive::ecu {

/// Builds the unit's estimator from its car and discrete model (both live as long as the unit).
using EstimatorFactory = std::function<std::unique_ptr<observer::StateEstimator>(
    const model::FullCarModel& car, const model::DiscreteModel& discrete)>;
/// Builds the unit's law from its car and discrete model: the law may keep pointers to both.
using LawFactory = std::function<std::unique_ptr<control::Controller>(const model::FullCarModel& car,
                                                                      const model::DiscreteModel& discrete)>;

class ControlUnit {
 public:
  /// The car of `vehicle` sampled every `ts` [s] with the sensors of `measurements`; the estimator and the
  /// law come from the factories (which may throw: the unit passes it on). The vehicle speed starts at
  /// `speed_mps` [m/s] (0: unknown). Throws std::invalid_argument for ts <= 0, a negative or non-finite
  /// speed or a factory that returns nothing, std::runtime_error when the law's first reset fails.
  ControlUnit(const model::VehicleParameters& vehicle, double ts, model::MeasurementSet measurements,
              const EstimatorFactory& make_estimator, const LawFactory& make_law, double speed_mps = 0.0);
  ControlUnit(const ControlUnit&) = delete;  // the law keeps pointers to car_ and discrete_
  ControlUnit& operator=(const ControlUnit&) = delete;

  /// Back to the start: estimate of a car at rest on a level road, the law's memory cleared, the last
  /// command the nominal damping. False (and the unit unchanged but for the estimate) when the law's reset
  /// failed.
  bool reset() noexcept;

  /// One period with the damping in force taken as the last command: y = y[k] (8) in the unit's
  /// measurement set, time = t_k [s]. Returns the command to apply now.
  const control::DampingCommand& step(const model::MeasurementVector& y, double time) noexcept;
  /// The same with the damping in force measured (4, N s/m): a non-finite entry takes the last command.
  const control::DampingCommand& step(const model::MeasurementVector& y,
                                      const model::CornerVector& damping_in_force, double time) noexcept;

  /// The vehicle speed the law is told from now on [m/s]; a non-finite or negative value is ignored
  /// (false). 0 means unknown.
  bool set_speed(double speed_mps) noexcept;
  double speed() const noexcept { return speed_mps_; }  ///< [m/s]

  const model::StateVector& state() const noexcept { return estimator_->state(); }  ///< x_hat[k|k] (14)
  const model::CornerVector& road() const noexcept { return estimator_->road(); }   ///< w_hat[k|k] (4, m)
  /// The last update used its measurement.
  bool estimate_ok() const noexcept { return estimator_->last_update_ok(); }
  const control::DampingCommand& last_command() const noexcept { return command_; }
  long steps() const noexcept { return steps_; }               ///< since reset
  long fallback_steps() const noexcept { return fallbacks_; }  ///< since reset
  const model::DampingBounds& bounds() const noexcept { return bounds_; }
  double ts() const noexcept { return discrete_.ts; }  ///< [s]
  model::MeasurementSet measurements() const noexcept { return discrete_.measurements.set; }
  std::string_view controller_name() const noexcept { return controller_->name(); }
  const model::FullCarModel& car() const noexcept { return car_; }

 private:
  model::FullCarModel car_;
  model::DiscreteModel discrete_;
  model::DampingBounds bounds_;
  std::unique_ptr<observer::StateEstimator> estimator_;
  std::unique_ptr<control::Controller> controller_;
  control::DampingCommand command_;
  model::CornerVector applied_;
  long steps_ = 0, fallbacks_ = 0;
  double speed_mps_ = 0.0;
};

}  // namespace semiactive::ecu
