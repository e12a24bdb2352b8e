#include "semiactive/sweep/sweep_run.hpp"

#include <cstdint>
#include <cstdio>

namespace semiactive::sweep {

namespace {

/// FNV-1a, 64 bits: a stable hash (std::hash may differ between builds).
std::uint64_t fnv1a(const std::string& text) {
  std::uint64_t h = 14695981039346656037ULL;
  for (const char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ULL;
  }
  return h;
}

std::string run_id(const SweepRun& run) {
  std::string text = run.scenario_label + '\n' + run.controller + '\n';
  for (const sim::ScenarioOverride& o : run.overrides) {
    // The type too: the string "1" and the integer 1 are different runs.
    text += o.key() + '=' + std::to_string(static_cast<int>(o.value().type())) + ':' + o.value_text() + '\n';
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(fnv1a(text)));
  return hex;
}

}  // namespace

std::vector<SweepRun> expand_runs(const SweepSpec& spec) {
  std::vector<SweepRun> runs;
  for (std::size_t s = 0; s < spec.scenarios.size(); ++s) {
    for (const std::string& controller : spec.controllers) {
      std::vector<const SweepDimension*> dims;
      for (const SweepDimension& d : spec.dimensions) {
        if (d.controller.empty() || d.controller == controller) dims.push_back(&d);
      }
      // An odometer over the dimensions' points.
      std::vector<std::size_t> digit(dims.size(), 0);
      while (true) {
        SweepRun run;
        run.index = runs.size();
        run.scenario_label = spec.scenario_labels[s];
        run.scenario_file = spec.scenarios[s];
        run.controller = controller;
        for (std::size_t d = 0; d < dims.size(); ++d) {
          const std::vector<sim::ScenarioOverride>& point = dims[d]->points[digit[d]];
          run.overrides.insert(run.overrides.end(), point.begin(), point.end());
        }
        run.id = run_id(run);
        runs.push_back(std::move(run));
        std::size_t d = dims.size();
        while (d > 0 && ++digit[d - 1] == dims[d - 1]->points.size()) digit[--d] = 0;
        if (d == 0) break;
      }
    }
  }
  return runs;
}

}  // namespace semiactive::sweep
