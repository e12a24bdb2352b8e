#pragma once
/// The comparison of controllers on one scenario as a Markdown table, each index with its change
/// against the reference (passive) run.
#include <string>
#include <utility>
#include <vector>

#include "semiactive/metrics/closed_loop_metrics.hpp"

namespace semiactive::metrics {

using NamedMetrics = std::vector<std::pair<std::string, ClosedLoopMetrics>>;

/// Rows in the given order; "value (+x.x %)" against the row named `reference` when present.
std::string markdown_table(const NamedMetrics& runs, const std::string& reference = "passive");

/// A metric by its JSON key (see ClosedLoopMetrics::to_json).
double metric_value(const ClosedLoopMetrics& m, const std::string& key);

}  // namespace semiactive::metrics
