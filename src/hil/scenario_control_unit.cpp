#include "semiactive/hil/scenario_control_unit.hpp"

#include <stdexcept>

#include "semiactive/catalogue/controller_factory.hpp"
#include "semiactive/control_setup/control_unit_setup.hpp"

namespace semiactive::hil {

std::unique_ptr<ecu::ControlUnit> make_scenario_control_unit(const sim::Scenario& scenario,
                                                             std::string_view controller) {
  const control_setup::ControlSetup setup = scenario.control_setup();
  if (setup.estimation == control_setup::Estimation::observer && scenario.preview.distance_m > 0.0) {
    throw std::invalid_argument(
        scenario.file.string() +
        ": preview: a road preview sensor is not an input of the ECU (its packets carry "
        "the eight measurements, the damping in force and the speed)");
  }
  return control_setup::make_control_unit(setup, scenario.vehicle, controller, scenario.speed_mps,
                                          catalogue::make_controller);
}

}  // namespace semiactive::hil
