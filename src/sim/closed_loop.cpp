#include "semiactive/sim/closed_loop.hpp"

#include <chrono>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "semiactive/catalogue/controller_factory.hpp"
#include "semiactive/control/mpc_settings.hpp"
#include "semiactive/control_setup/control_unit_setup.hpp"
#include "semiactive/damper/er_damper.hpp"
#include "semiactive/damper/ideal_damper.hpp"
#include "semiactive/model/damping_bounds.hpp"
#include "semiactive/model/discretisation.hpp"
#include "semiactive/plant/sensors.hpp"
#include "semiactive/road/wheel_road.hpp"
#include "semiactive/sim/fault.hpp"
#include "semiactive/sim/observer_estimator.hpp"

namespace semiactive::sim {

namespace {
const std::vector<std::string> kPerCorner = {
    "z_r",     "z_r_hat", "deflection",   "deflection_rate", "deflection_rate_hat", "dynamic_tyre_load",
    "command", "damping", "damper_force", "tyre_force"};
}  // namespace

std::vector<std::string> log_columns() {
  std::vector<std::string> c = {"time"};
  for (const std::string& s : model::FullCarModel::state_names()) c.push_back(s);
  for (const std::string& s : model::FullCarModel::state_names()) c.push_back(s + "_hat");
  c.push_back("heave_acceleration");
  c.push_back("heave_acceleration_start");
  for (const std::string& base : kPerCorner) {
    for (auto corner : model::kCornerNames) c.push_back(base + "_" + std::string(corner));
  }
  for (const char* s :
       {"controller_time_us", "fallback", "solver_iterations", "commands_outside", "dissipated_energy",
        "road_work", "energy", "estimate_ok", "estimator_reset", "fallback_reasons"}) {
    c.push_back(s);
  }
  // The measurement as the control unit received it (faults included): four body accelerations, then four
  // positions (unsprung displacements or suspension deflections, by the measurement set).
  for (const char* base : {"measured_acceleration", "measured_position"}) {
    for (auto corner : model::kCornerNames) c.push_back(std::string(base) + "_" + std::string(corner));
  }
  return c;
}

namespace {

/// What the log records of the controller side of one period: held over the period's plant steps.
struct PeriodRecord {
  const ecu::ControlUnit* unit = nullptr;
  const model::MeasurementVector* measurement = nullptr;  ///< as the unit received it
  control::DampingCommand command;
  double controller_time_us = 0.0;
};

/// Which row fill_row writes: a control instant t_k, or the end of a plant integration step.
enum class Row { control, plant_step };

/// Fills one log row (log_columns() order) from the plant now and the period's record. `car` is the
/// controller's model (its estimate's deflection rates), plant.car() the true car.
/// The heave acceleration jumps where the damping does, so a row holds its two one-sided values: a plant
/// step's row the value at the step's end and at its start, both with the damping that acted over the step
/// (the metrics integrate their squares by the trapezoid); a control row the value at t_k with the damping
/// before the new command, and (set once the plant has taken the command) the value right after it.
void fill_row(std::vector<double>& row, const model::FullCarModel& car, const plant::FullCarPlant& plant,
              const PeriodRecord& period, Row kind) {
  const model::FullCarModel& truth = plant.car();
  const model::StateVector& x = plant.state();
  const model::CornerVector w = plant.road();
  const ecu::ControlUnit& unit = *period.unit;
  std::size_t j = 0;
  row[j++] = plant.time();
  for (int i = 0; i < model::kStates; ++i) row[j++] = x(i);
  for (int i = 0; i < model::kStates; ++i) row[j++] = unit.state()(i);
  constexpr int heave = model::state::velocity + model::state::heave;
  if (kind == Row::plant_step) {
    row[j++] = plant.step_end_derivative()(heave);
    row[j++] = plant.step_start_derivative()(heave);
  } else {
    row[j++] = plant.derivative()(heave);
    row[j++] = 0.0;  // heave_acceleration_start: set once the damper has taken the command
  }
  // The dynamic tyre load is the total contact force beyond the static load: -static when the wheel is off
  // the road, kt (z_r - z_us) while it is on it.
  const model::CornerVector tyre = plant.tyre_force();
  const model::CornerValues static_load = truth.parameters().static_tyre_load();
  model::CornerVector load;
  for (int c = 0; c < 4; ++c) load(c) = tyre(c) - static_load[c];
  const model::CornerVector per_corner[] = {w,
                                            unit.road(),
                                            truth.deflection(x),
                                            truth.deflection_rate(x),
                                            car.deflection_rate(unit.state()),
                                            load,
                                            period.command.damping,
                                            plant.damping(),
                                            plant.damper_force(),
                                            tyre};
  for (const model::CornerVector& v : per_corner) {
    for (int c = 0; c < model::kCorners; ++c) row[j++] = v(c);
  }
  row[j++] = period.controller_time_us;
  row[j++] = period.command.fallback ? 1.0 : 0.0;
  row[j++] = period.command.solver_iterations;
  row[j++] = 0.0;  // commands_outside: set once the damper has taken the command
  row[j++] = plant.dissipated_energy();
  row[j++] = plant.road_work();
  row[j++] = plant.energy();
  row[j++] = unit.estimate_ok() ? 1.0 : 0.0;
  row[j++] = unit.last_report().estimator_reset ? 1.0 : 0.0;
  row[j++] = static_cast<double>(unit.last_report().fallback);
  for (int i = 0; i < model::kMeasurements; ++i) row[j++] = (*period.measurement)(i);
}

/// The scenario's dampers: ideal (the force law of the model) or ER (its own force law), both with the
/// vehicle's valve lag.
std::unique_ptr<damper::DamperModel> make_damper(const Scenario& scenario,
                                                 const model::DampingBounds& bounds) {
  const double lag = scenario.vehicle.damper.time_constant;
  if (scenario.damper == DamperKind::ideal) return std::make_unique<damper::IdealDamper>(bounds, lag);
  return std::make_unique<damper::ErDamper>(bounds, lag, scenario.er_damper);
}

/// The two logs of a run, their rows reserved: one a control period, one a plant step.
metrics::ClosedLoopLog empty_logs(const Scenario& scenario, const model::FullCarModel& plant_car) {
  const long steps = scenario.steps();
  const long substeps = std::lround(scenario.ts / scenario.plant.step);
  const std::vector<std::string> columns = log_columns();
  return {metrics::SimulationLog(columns, static_cast<std::size_t>(steps)),
          metrics::SimulationLog(columns, static_cast<std::size_t>(steps * substeps)), scenario.ts,
          scenario.plant.step, plant_car.parameters().static_tyre_load()};
}

}  // namespace

std::unique_ptr<control::Controller> make_scenario_controller(const Scenario& scenario, std::string_view name,
                                                              const model::FullCarModel& car,
                                                              const model::DiscreteModel& discrete) {
  realtime_catalogue::ControllerContext context{
      &car,
      &discrete,
      scenario.speed_mps,
      column_reach_m(scenario.preview, scenario.speed_mps, scenario.ts),
      scenario.preview.delay_s,
      scenario.preview.noise_m};
  context.damper = control_setup::plant_dampers(scenario.control_setup(), scenario.vehicle);
  std::optional<io::TomlTable> settings = scenario.controller_settings(name);
  return catalogue::make_controller(name, context, settings ? &*settings : nullptr);
}

namespace {

/// The period an ECU runs (ecu::ControlUnit: the checks, the estimator behind the divergence test, the
/// law, the fallback, the clamp, the counters), built as the C interface builds it, with the scenario's
/// estimator and the named law unless the options bring their own; the loop adds the plant and the log.
std::unique_ptr<ecu::ControlUnit> make_unit(const Scenario& scenario, std::string_view controller_name,
                                            const RunOptions& options) {
  return std::make_unique<ecu::ControlUnit>(
      scenario.vehicle, scenario.ts, scenario.sensors.set,
      [&](const model::FullCarModel& car, const model::DiscreteModel&) {
        return options.estimator ? options.estimator(scenario, car) : make_state_estimator(scenario, car);
      },
      [&](const model::FullCarModel& car, const model::DiscreteModel& discrete) {
        return options.controller ? options.controller(scenario, car, discrete)
                                  : make_scenario_controller(scenario, controller_name, car, discrete);
      },
      scenario.speed_mps,
      options.checks ? *options.checks : control_setup::period_checks(scenario.control_setup()));
}

/// The columns known only once the damper has taken the period's command, set on the period's control
/// row and its first plant row.
struct LateColumns {
  std::size_t outside;  ///< commands_outside
  std::size_t start;    ///< heave_acceleration_start

  void set(metrics::ClosedLoopLog& log, std::size_t first_plant_row, int commands_outside) const {
    const std::size_t control_row = log.control.rows() - 1;
    log.control.set(control_row, outside, commands_outside);
    log.plant.set(first_plant_row, outside, commands_outside);
    log.control.set(control_row, start, log.plant.at(first_plant_row, start));
  }
};

}  // namespace

metrics::ClosedLoopLog run_closed_loop(const Scenario& scenario, std::string_view controller_name,
                                       const RunOptions& options) {
  const model::DampingBounds bounds = model::DampingBounds::of(scenario.vehicle);
  // The plant's car may carry a payload the controller's model does not know of.
  const model::FullCarModel plant_car(faulty_vehicle(scenario.vehicle, scenario.faults));
  FaultInjector faults(scenario.faults, scenario.ts, bounds.c_min, bounds.c_max,
                       scenario.vehicle.damper.time_constant);
  const road::WheelRoad road(road::make_road_profile(scenario.road), scenario.speed_mps,
                             scenario.vehicle.wheelbase(), scenario.start_distance_m,
                             road::HalfTracks{scenario.vehicle.tf, scenario.vehicle.tr});
  plant::FullCarPlant plant(plant_car, make_damper(scenario, bounds), road, scenario.plant);
  plant::Sensors sensors(scenario.sensors);
  std::optional<RoadPreviewSensor> preview_sensor;
  control::RoadPreview preview;
  if (scenario.preview.distance_m > 0.0) {
    preview_sensor.emplace(road, scenario.preview, scenario.ts, control::kMaxHorizon);
    preview_sensor->measure(0.0, preview);  // sizes the buffer before the loop
  }

  const std::unique_ptr<ecu::ControlUnit> control_unit = make_unit(scenario, controller_name, options);
  ecu::ControlUnit& unit = *control_unit;
  const model::FullCarModel& car = unit.car();

  plant.reset(0.0);

  const long steps = scenario.steps();
  metrics::ClosedLoopLog out = empty_logs(scenario, plant_car);
  std::vector<double> row(out.control.columns().size());
  model::CornerVector applied = plant.damping();
  long next_report = steps / 10;
  model::MeasurementVector y = model::MeasurementVector::Zero();
  PeriodRecord period;
  period.unit = &unit;
  period.measurement = &y;
  const plant::FullCarPlant::StepObserver record_plant_step = [&](const plant::FullCarPlant& p) {
    fill_row(row, car, p, period, Row::plant_step);
    out.plant.append(row);
  };
  const LateColumns late{out.control.index("commands_outside"),
                         out.control.index("heave_acceleration_start")};

  for (long k = 0; k < steps; ++k) {
    y = sensors.measure(plant);
    faults.measure(plant.time(), y);
    if (preview_sensor) preview_sensor->measure(plant.time(), preview);
    // The timed control step is the ECU's period; a simulator shows its perfect estimator the truth first.
    unit.observe_truth(plant.state(), plant.road());
    const auto start = std::chrono::steady_clock::now();
    period.command = unit.step(y, applied, plant.time(), preview_sensor ? &preview : nullptr);
    const auto stop = std::chrono::steady_clock::now();
    period.controller_time_us = std::chrono::duration<double, std::micro>(stop - start).count();

    // The control row: the state at t_k with the forces in effect before the new command.
    fill_row(row, car, plant, period, Row::control);
    out.control.append(row);
    const std::size_t first_plant_row = out.plant.rows();
    // Counted on the command before the unit's clamp; the faulty actuators (stuck, slow, delayed) stay in
    // the bounds.
    const int outside = unit.last_report().clamped_corners;
    model::CornerVector actuated = period.command.damping;
    faults.actuate(plant.time(), actuated);
    plant.advance(scenario.ts, actuated, record_plant_step);
    late.set(out, first_plant_row, outside);
    applied = plant.damping();
    if (options.progress && k + 1 >= next_report) {
      options.progress(static_cast<double>(k + 1) / static_cast<double>(steps));
      next_report += std::max(1L, steps / 10);
    }
  }
  return out;
}

}  // namespace semiactive::sim
