#include "semiactive/sweep/monte_carlo.hpp"

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

namespace semiactive::sweep {

namespace {

/// A uniform double in [0, 1) from the top 53 bits of one draw.
double unit(std::mt19937_64& engine) {
  return static_cast<double>(engine() >> 11) * 0x1.0p-53;
}

double number(const toml::table& table, const char* name, const std::string& where) {
  const toml::node* node = table.get(name);
  if (node == nullptr) throw std::invalid_argument(where + ": missing \"" + name + "\"");
  if (const auto v = node->value<double>(); v && (node->is_floating_point() || node->is_integer())) return *v;
  throw std::invalid_argument(where + "." + name + ": must be a number");
}

}  // namespace

MonteCarloParameter parse_monte_carlo_parameter(const std::string& key, const toml::table& table,
                                                const std::string& file) {
  const std::string where = file + ": monte_carlo.parameters.\"" + key + "\"";
  MonteCarloParameter p;
  p.key = key;
  const auto distribution = table["distribution"].value<std::string>();
  if (!distribution)
    throw std::invalid_argument(where + ": needs distribution = \"uniform\", \"normal\" or \"choice\"");
  auto allow = [&](std::initializer_list<std::string_view> keys) {
    for (const auto& [k, v] : table) {
      if (k == "distribution") continue;
      bool known = false;
      for (std::string_view a : keys) known = known || k == a;
      if (!known)
        throw std::invalid_argument(where + "." + std::string(k.str()) + ": unknown key for distribution \"" +
                                    *distribution + "\"");
    }
  };
  if (*distribution == "uniform") {
    allow({"low", "high"});
    p.kind = MonteCarloParameter::Kind::uniform;
    p.low = number(table, "low", where);
    p.high = number(table, "high", where);
    p.integer = table.get("low")->is_integer() && table.get("high")->is_integer();
    if (!(p.high > p.low) && !(p.integer && p.high == p.low))
      throw std::invalid_argument(where + ": high must be greater than low");
  } else if (*distribution == "normal") {
    allow({"mean", "std"});
    p.kind = MonteCarloParameter::Kind::normal;
    p.mean = number(table, "mean", where);
    p.std = number(table, "std", where);
    if (!(p.std >= 0.0) || !std::isfinite(p.std)) throw std::invalid_argument(where + ".std: must be >= 0");
  } else if (*distribution == "choice") {
    allow({"values"});
    p.kind = MonteCarloParameter::Kind::choice;
    const toml::array* values = table["values"].as_array();
    if (values == nullptr || values->empty())
      throw std::invalid_argument(where + ".values: must be a non-empty list");
    p.values = *values;
  } else {
    throw std::invalid_argument(where + ".distribution: unknown \"" + *distribution +
                                "\" (uniform, normal or choice)");
  }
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
