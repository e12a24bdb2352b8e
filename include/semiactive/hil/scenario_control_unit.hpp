#pragma once
/// The ECU's control unit a simulation scenario describes (`semiactive ecu --scenario`): the scenario's car,
/// speed and controller side, with any law of the catalogue (optimal-mpc included).
#include <memory>
#include <string_view>

#include "semiactive/ecu/control_unit.hpp"
#include "semiactive/sim/scenario.hpp"

namespace semiactive::hil {

/// Throws std::invalid_argument when the scenario has a road preview sensor (not an input of the unit),
/// and whatever control_setup::make_control_unit throws (the true state, an unknown law, a bad setting, the
/// observer's design or gain file). The vehicle speed starts at the scenario's.
std::unique_ptr<ecu::ControlUnit> make_scenario_control_unit(const sim::Scenario& scenario,
                                                             std::string_view controller);

}  // namespace semiactive::hil
