#include "semiactive/sweep/monte_carlo.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "semiactive/io/toml_table.hpp"

namespace semiactive::sweep {

namespace {

/// A uniform double in [0, 1) from the top 53 bits of one draw.
double unit(std::mt19937_64& engine) {
  return static_cast<double>(engine() >> 11) * 0x1.0p-53;
}

}  // namespace

MonteCarloParameter parse_monte_carlo_parameter(const std::string& key, const toml::table& table,
                                                const std::string& file) {
  io::TomlTable t(table, file, "monte_carlo.parameters.\"" + key + "\"");
  MonteCarloParameter p;
  p.key = key;
  const std::string distribution = t.string("distribution");
  if (distribution == "uniform") {
    p.kind = MonteCarloParameter::Kind::uniform;
    p.low = t.number("low");
    p.high = t.number("high");
    p.integer = t.value("low").is_integer() && t.value("high").is_integer();
    if (!(p.high > p.low) && !(p.integer && p.high == p.low)) t.fail("high", "must be greater than low");
  } else if (distribution == "normal") {
    p.kind = MonteCarloParameter::Kind::normal;
    p.mean = t.number("mean");
    p.std = t.number("std");
    if (!(p.std >= 0.0)) t.fail("std", "must be >= 0");
  } else if (distribution == "choice") {
    p.kind = MonteCarloParameter::Kind::choice;
    const toml::array* values = t.value("values").as_array();
    if (values == nullptr || values->empty()) t.fail("values", "must be a non-empty list");
    p.values = *values;
  } else {
    t.fail("distribution", "unknown \"" + distribution + "\" (uniform, normal or choice)");
  }
  t.finish();
  return p;
}

std::vector<std::vector<sim::ScenarioOverride>> draw_monte_carlo(
    const std::vector<MonteCarloParameter>& parameters, std::size_t samples, std::uint64_t seed) {
  std::mt19937_64 engine(seed);
  std::vector<std::vector<sim::ScenarioOverride>> points;
  points.reserve(samples);
  for (std::size_t s = 0; s < samples; ++s) {
    std::vector<sim::ScenarioOverride> point;
    for (const MonteCarloParameter& p : parameters) {
      switch (p.kind) {
        case MonteCarloParameter::Kind::uniform:
          if (p.integer) {
            const double span = p.high - p.low + 1.0;
            const double k = std::min(std::floor(unit(engine) * span), span - 1.0);
            point.emplace_back(p.key, toml::value<std::int64_t>(static_cast<std::int64_t>(p.low + k)));
          } else {
            point.emplace_back(p.key, toml::value<double>(p.low + (p.high - p.low) * unit(engine)));
          }
          break;
        case MonteCarloParameter::Kind::normal: {
          // Box-Muller, one normal from two uniforms (1 - u is in (0, 1], so the log is finite).
          const double u1 = 1.0 - unit(engine);
          const double u2 = unit(engine);
          const double z = std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
          point.emplace_back(p.key, toml::value<double>(p.mean + p.std * z));
          break;
        }
        case MonteCarloParameter::Kind::choice: {
          const double n = static_cast<double>(p.values.size());
          const auto i = static_cast<std::size_t>(std::min(std::floor(unit(engine) * n), n - 1.0));
          point.emplace_back(p.key, *p.values.get(i));
          break;
        }
      }
    }
    points.push_back(std::move(point));
  }
  return points;
}

}  // namespace semiactive::sweep
