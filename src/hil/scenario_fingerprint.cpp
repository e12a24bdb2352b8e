#include "semiactive/hil/scenario_fingerprint.hpp"

#include <sstream>
#include <string>

#include <toml++/toml.h>

namespace semiactive::hil {

ecu::LinkFingerprint scenario_link_fingerprint(const sim::Scenario& scenario, std::string_view law) {
  std::uint64_t settings = 0;
  if (!law.empty()) {
    std::ostringstream text;
    const toml::table* table = nullptr;
    if (scenario.document) {
      if (const toml::table* controllers = (*scenario.document)["controllers"].as_table())
        table = (*controllers)[law].as_table();
    }
    if (table) text << toml::toml_formatter(*table);
    const std::string s = text.str();
    settings = ecu::fnv1a(std::as_bytes(std::span(s.data(), s.size())));
  }
  return ecu::make_link_fingerprint(scenario.ts, scenario.sensors.set, scenario.vehicle, law, settings);
}

}  // namespace semiactive::hil
