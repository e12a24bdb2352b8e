#pragma once
/// The link fingerprint (ecu/link_fingerprint.hpp) of what a scenario configures: its Ts, measurement set
/// and car, and the law with its [controllers.<law>] table. `semiactive ecu` and `semiactive hil` each
/// compute it from their own scenario file and refuse to run when the two differ.
#include <string_view>

#include "semiactive/ecu/link_fingerprint.hpp"
#include "semiactive/sim/scenario.hpp"

namespace semiactive::hil {

/// `law` empty: the law is not known (not compared). The settings fingerprint is FNV-1a of the law's
/// table as TOML text (a scenario without the table: the fingerprint of an empty table, the defaults).
ecu::LinkFingerprint scenario_link_fingerprint(const sim::Scenario& scenario, std::string_view law);

}  // namespace semiactive::hil
