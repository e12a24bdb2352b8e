#pragma once
/// The ECU server's counters as JSON, for the report of `semiactive ecu` (the counters themselves are a
/// plain struct of the link, ecu_link/ecu_server.hpp).
#include <nlohmann/json.hpp>

#include "semiactive/ecu_link/ecu_server.hpp"

namespace semiactive::io {

/// Every counter under its field's name.
nlohmann::json to_json(const ecu_link::EcuCounters& counters);

}  // namespace semiactive::io
