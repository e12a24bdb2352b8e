#include "semiactive/io/ecu_counters_json.hpp"

namespace semiactive::io {

nlohmann::json to_json(const ecu_link::EcuCounters& c) {
  return {{"received", c.received},
          {"answered", c.answered},
          {"malformed", c.malformed},
          {"bad_version", c.bad_version},
          {"bad_checksum", c.bad_checksum},
          {"foreign_sender", c.foreign_sender},
          {"no_session", c.no_session},
          {"config_mismatch", c.config_mismatch},
          {"stale", c.stale},
          {"out_of_window", c.out_of_window},
          {"sequence_gaps", c.sequence_gaps},
          {"watchdog_trips", c.watchdog_trips},
          {"last_watchdog_reaction_ms", c.last_watchdog_reaction_ms},
          {"compute_us_max", c.compute_us_max}};
}

}  // namespace semiactive::io
