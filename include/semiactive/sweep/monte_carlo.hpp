#pragma once
/// The random samples of a sweep's [monte_carlo] table (sweep_spec.hpp): a distribution per key, drawn
/// from one seeded stream. The draws use only std::mt19937_64 (its output is fixed by the standard) and
/// explicit formulas, not the implementation-defined std:: distributions, so that every machine of a
/// cluster expands a sweep file into the same runs.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "semiactive/sim/scenario_override.hpp"

namespace semiactive::sweep {

/// One parameter's distribution.
struct MonteCarloParameter {
  enum class Kind { uniform, normal, choice };
  std::string key;  ///< dotted scenario or controller key
  Kind kind = Kind::uniform;
  double low = 0.0, high = 0.0;  ///< uniform: [low, high)
  bool integer = false;          ///< uniform with integer bounds: an integer in [low, high]
  double mean = 0.0, std = 0.0;  ///< normal
  toml::array values;            ///< choice: each equally likely
};

/// Reads `{ distribution = "uniform" | "normal" | "choice", ... }` for `key` (io::TomlTable: each key of the
/// distribution read, no other); throws std::invalid_argument "file: monte_carlo.parameters."key".low:
/// reason".
MonteCarloParameter parse_monte_carlo_parameter(const std::string& key, const toml::table& table,
                                                const std::string& file);

/// `samples` points, each one override per parameter (in `parameters` order), drawn sample by sample.
std::vector<std::vector<sim::ScenarioOverride>> draw_monte_carlo(
    const std::vector<MonteCarloParameter>& parameters, std::size_t samples, std::uint64_t seed);

}  // namespace semiactive::sweep
