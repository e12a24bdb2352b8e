#include "semiactive/control_setup/control_unit_setup.hpp"

#include <optional>
#include <stdexcept>
#include <string>

#include "semiactive/control_setup/estimator_setup.hpp"
#include "semiactive/control_setup/physical_ranges.hpp"

namespace semiactive::control_setup {

ecu::PeriodChecks period_checks(const ControlSetup& setup) {
  const double accel =
      setup.acceleration_noise > 0.0 ? setup.acceleration_noise : setup.observer_design.noise_accel;
  const double position =
      setup.position_noise > 0.0 ? setup.position_noise : setup.observer_design.noise_position;
  model::MeasurementVector noise;
  noise << accel, accel, accel, accel, position, position, position, position;
  if (setup.estimation == Estimation::observer) return ecu::PeriodChecks::observer(noise);
  return ecu::PeriodChecks{};
}

control::DamperPrediction plant_dampers(const ControlSetup& setup, const model::VehicleParameters& vehicle) {
  return setup.er_damper ? control::damper_prediction("er", vehicle, *setup.er_damper)
                         : control::damper_prediction("lagged", vehicle, model::ErDamperLaw{});
}

std::unique_ptr<ecu::ControlUnit> make_control_unit(const ControlSetup& setup,
                                                    const model::VehicleParameters& vehicle,
                                                    std::string_view controller, double speed_mps,
                                                    const LawByName& make_law) {
  if (setup.estimation != Estimation::observer) {
    throw std::invalid_argument(
        setup.file.string() +
        ": control.estimation: an ECU has only its measurements, it needs \"observer\" "
        "(the scenario asks for \"true-state\")");
  }
  check_control_period(setup.ts, setup.file);
  check_valve_against_period(setup, vehicle);
  check_speed(speed_mps, setup.file.string() + ": speed");
  const auto estimator = [&setup](const model::FullCarModel& car, const model::DiscreteModel&) {
    return make_online_estimator(setup, car);
  };
  const auto law = [&](const model::FullCarModel& car, const model::DiscreteModel& discrete) {
    realtime_catalogue::ControllerContext context{&car, &discrete, speed_mps, 0.0, 0.0};
    context.damper = plant_dampers(setup, vehicle);
    std::optional<io::TomlTable> settings = setup.controller_settings(controller);
    return make_law(controller, context, settings ? &*settings : nullptr);
  };
  return std::make_unique<ecu::ControlUnit>(vehicle, setup.ts, setup.measurements, estimator, law, speed_mps,
                                            period_checks(setup));
}

}  // namespace semiactive::control_setup
