#include "semiactive/sweep/run_scenario.hpp"

#include <stdexcept>

#include "semiactive/io/toml_table.hpp"
#include "semiactive/io/vehicle_file.hpp"

namespace semiactive::sweep {

sim::Scenario load_run_scenario(const std::filesystem::path& file,
                                const std::vector<sim::ScenarioOverride>& overrides) {
  std::vector<sim::ScenarioOverride> scenario_keys, vehicle_keys;
  for (const sim::ScenarioOverride& o : overrides) {
    if (o.key().starts_with(kVehicleKeyPrefix))
      vehicle_keys.emplace_back(o.key().substr(kVehicleKeyPrefix.size()), o.value());
    else
      scenario_keys.push_back(o);
  }
  sim::Scenario scenario = sim::load_scenario(file, scenario_keys);
  if (vehicle_keys.empty()) return scenario;
  // The vehicle file read again with the changes, so that a changed value meets the file's own checks
  // (unknown key, type, physical range).
  const std::string vehicle_file = scenario.vehicle_file.string();
  try {
    toml::table document = io::parse_toml_file(scenario.vehicle_file);
    sim::apply_overrides(document, vehicle_keys, vehicle_file);
    scenario.vehicle = io::parse_vehicle(document, vehicle_file);
  } catch (const std::exception& e) {
    throw std::invalid_argument(file.string() + ": " + std::string(kVehicleKeyPrefix) +
                                "* (a key of the vehicle file scenario.vehicle names): " + e.what());
  }
  return scenario;
}

}  // namespace semiactive::sweep
