#pragma once
/// The logs of a run are metrics types (metrics/simulation_log.hpp: the metrics read them without the
/// simulator); their names in the simulator's namespace, for the code that writes them.
#include "semiactive/metrics/simulation_log.hpp"

namespace semiactive::sim {

using metrics::ClosedLoopLog;
using metrics::SimulationLog;
using metrics::write_file_atomically;

}  // namespace semiactive::sim
