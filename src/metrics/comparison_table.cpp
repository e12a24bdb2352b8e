#include "semiactive/metrics/comparison_table.hpp"

#include <cmath>
#include <cstdio>

namespace semiactive::metrics {

double metric_value(const ClosedLoopMetrics& m, const std::string& key) {
  return m.to_json().at(key).get<double>();
}

std::string markdown_table(const NamedMetrics& runs, const std::string& reference) {
  const ClosedLoopMetrics* base = nullptr;
  for (const auto& [name, m] : runs) {
    if (name == reference) base = &m;
  }
  const auto& columns = comparison_columns();
  std::string out = "| controller |";
  std::string rule = "|---|";
  for (const MetricColumn& c : columns) {
    out += " " + c.label + " [" + c.unit + "] |";
    rule += "---:|";
  }
  out += "\n" + rule + "\n";
  char cell[64];
  for (const auto& [name, m] : runs) {
    out += "| " + name + " |";
    for (const MetricColumn& c : columns) {
      const double v = metric_value(m, c.key) * c.scale;
      std::snprintf(cell, sizeof cell, " %.4g", v);
      out += cell;
      if (base != nullptr && &m != base && c.key != "controller_time_p99_us") {
        const double b = metric_value(*base, c.key) * c.scale;
        // A reference below 1e-12 in SI units is rounding noise (a symmetric road gives the passive car
        // ~1e-20 rad of roll): a change against it means nothing, so none is printed.
        if (std::fabs(metric_value(*base, c.key)) > 1e-12) {
          std::snprintf(cell, sizeof cell, " (%+.1f %%)", 100.0 * (v - b) / std::fabs(b));
          out += cell;
        }
      }
      out += " |";
    }
    out += "\n";
  }
  return out;
}

}  // namespace semiactive::metrics
