#pragma once
/// The scenario of one run of a sweep: its file with the run's changes. A key is a key of the scenario file
/// ("sensors.seed", "road.0.seed", "fault.0.mass_change", "controllers.lpv-mpc.roll_weight"), or, under
/// `vehicle.`, a key of the vehicle file the scenario names ("vehicle.body.sprung_mass" [kg],
/// "vehicle.front.spring_stiffness" [N/m], "vehicle.damper.c_max" [N s/m]; the layout of
/// io/vehicle_file.hpp): the car itself is changed, so the controllers' models see it too (a payload only
/// the plant carries is the scenario's "payload" fault). Every changed value is read and checked by the
/// same reader as a value written in the file.
#include <filesystem>
#include <string_view>
#include <vector>

#include "semiactive/sim/scenario.hpp"
#include "semiactive/sim/scenario_override.hpp"

namespace semiactive::sweep {

/// The prefix of the keys that change the scenario's vehicle file.
inline constexpr std::string_view kVehicleKeyPrefix = "vehicle.";

/// Reads `file` with `overrides` applied (scenario keys to the scenario file, `vehicle.` keys to its vehicle
/// file). Throws std::invalid_argument "file: key: reason" (for a vehicle key, the scenario file, the
/// vehicle file and the key in it).
sim::Scenario load_run_scenario(const std::filesystem::path& file,
                                const std::vector<sim::ScenarioOverride>& overrides);

}  // namespace semiactive::sweep
