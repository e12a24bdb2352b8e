#include "semiactive/sweep/sweep_spec.hpp"

#include <algorithm>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>

#include "semiactive/catalogue/controller_factory.hpp"
#include "semiactive/io/toml_table.hpp"
#include "semiactive/sweep/monte_carlo.hpp"

namespace semiactive::sweep {

namespace {

constexpr std::string_view controllers_prefix = "controllers.";

/// The controller a key belongs to ("controllers.<name>.<key>"), or "" for a scenario key.
std::string controller_of(const std::string& key) {
  if (!key.starts_with(controllers_prefix)) return "";
  const std::string rest = key.substr(controllers_prefix.size());
  const auto dot = rest.find('.');
  return dot == std::string::npos ? rest : rest.substr(0, dot);
}

/// The grid's leaves as dotted keys: bare dotted keys make nested tables, quoted ones a single key.
void flatten(io::TomlTable& table, const std::string& prefix,
             std::vector<std::pair<std::string, const toml::node*>>& leaves) {
  for (const std::string& key : table.keys()) {
    const std::string path = prefix.empty() ? key : prefix + "." + key;
    const toml::node& node = table.value(key);
    if (node.is_table()) {
      io::TomlTable sub = table.table(key);
      flatten(sub, path, leaves);
    } else {
      leaves.emplace_back(path, &node);
    }
  }
}

/// The number of runs expand_runs() would make (in floating point: a product of sizes can overflow),
/// refused above kMaxSweepRuns with the count before any run description is made.
void check_run_count(const SweepSpec& spec, bool with_monte_carlo) {
  double runs = 0.0;
  for (const std::string& controller : spec.controllers) {
    double per_scenario = 1.0;
    for (const SweepDimension& d : spec.dimensions) {
      if (d.controller.empty() || d.controller == controller)
        per_scenario *= static_cast<double>(d.points.size());
    }
    runs += per_scenario;
  }
  runs *= static_cast<double>(spec.scenarios.size());
  if (runs <= kMaxSweepRuns) return;
  std::ostringstream count;
  count << runs;
  throw std::invalid_argument(
      spec.file.string() + ": " + (with_monte_carlo ? "[grid] with monte_carlo.samples" : "[grid]") +
      ": gives " + count.str() + " runs (" + std::to_string(spec.scenarios.size()) + " scenarios, " +
      std::to_string(spec.controllers.size()) + " controllers and the values of each key), at most " +
      std::to_string(static_cast<long>(kMaxSweepRuns)) + ": fewer values, or split the sweep");
}

/// A key of [grid] or [monte_carlo.parameters] as written in the file: a dotted key, quoted.
std::string quoted(const std::string& key) {
  return "\"" + key + "\"";
}

/// The parameters of [monte_carlo.parameters]: bare dotted keys make nested tables, so a parameter is the
/// first table down a path that has a "distribution". `parameters` names the key in an error.
void monte_carlo_leaves(io::TomlTable& table, const std::string& prefix, const io::TomlTable& parameters,
                        std::vector<std::pair<std::string, const toml::table*>>& leaves) {
  for (const std::string& key : table.keys()) {
    const std::string path = prefix.empty() ? key : prefix + "." + key;
    const toml::table* sub = table.value(key).as_table();
    if (sub == nullptr)
      parameters.fail(quoted(path),
                      "must be a table { distribution = \"uniform\" | \"normal\" | \"choice\", ... }");
    io::TomlTable next = table.table(key);
    if (next.has("distribution")) {
      leaves.emplace_back(path, sub);
    } else {
      monte_carlo_leaves(next, path, parameters, leaves);
    }
  }
}

/// [monte_carlo]: one more dimension, `samples` points drawn from the seed.
void add_monte_carlo(io::TomlTable& mc, const std::map<std::string, std::vector<sim::ScenarioOverride>>& grid,
                     SweepSpec& spec) {
  const std::int64_t samples = mc.integer("samples");
  if (samples < 1 || samples > kMaxMonteCarloSamples)
    mc.fail("samples", "must be an integer in [1, " + std::to_string(kMaxMonteCarloSamples) + "], got " +
                           std::to_string(samples));
  const std::int64_t seed = mc.integer("seed");
  if (seed < 0) mc.fail("seed", "must be an integer >= 0");
  io::TomlTable parameters = mc.table("parameters");
  mc.finish();
  if (parameters.keys().empty()) mc.fail("parameters", "must be a table of key = { distribution = ... }");
  std::vector<std::pair<std::string, const toml::table*>> leaves;
  monte_carlo_leaves(parameters, "", parameters, leaves);
  SweepDimension d;
  std::vector<MonteCarloParameter> drawn;
  std::set<std::string> seen;
  for (const auto& [key, table] : leaves) {
    const std::string where = quoted(key);
    if (!seen.insert(key).second)
      parameters.fail(where, "is given twice (quoted \"a.b\" and bare a.b are the same key): give it once");
    if (grid.contains(key)) parameters.fail(where, "is also a key of [grid]: a key is varied by one of them");
    const std::string controller = controller_of(key);
    if (!controller.empty() &&
        std::find(spec.controllers.begin(), spec.controllers.end(), controller) == spec.controllers.end())
      parameters.fail(
          where, "is a setting of controller \"" + controller + "\", which sweep.controllers does not run");
    if (!d.keys.empty() && controller != d.controller)
      parameters.fail(where, "belongs to another controller's table (or to the scenario) than \"" +
                                 d.keys.front() +
                                 "\": the samples vary the runs of one controller, or all runs");
    d.controller = controller;
    d.keys.push_back(key);
    drawn.push_back(parse_monte_carlo_parameter(key, *table, mc.file()));
  }
  spec.monte_carlo_samples = static_cast<std::size_t>(samples);
  spec.monte_carlo_seed = static_cast<std::uint64_t>(seed);
  d.points = draw_monte_carlo(drawn, spec.monte_carlo_samples, spec.monte_carlo_seed);
  spec.dimensions.push_back(std::move(d));
}

/// sweep.zip: groups of grid keys varied together, each a list of at least two strings.
std::vector<std::vector<std::string>> zip_groups(io::TomlTable& sweep) {
  std::vector<std::vector<std::string>> groups;
  if (!sweep.has("zip")) return groups;
  const toml::array* zip = sweep.value("zip").as_array();
  if (zip == nullptr) sweep.fail("zip", "must be a list of lists of grid keys");
  for (const toml::node& g : *zip) {
    const toml::array* group = g.as_array();
    if (group == nullptr || group->size() < 2 || !group->is_homogeneous(toml::node_type::string))
      sweep.fail("zip", "each group must be a list of at least two grid keys (strings)");
    std::vector<std::string> keys;
    for (const toml::node& k : *group) keys.push_back(k.as_string()->get());
    groups.push_back(std::move(keys));
  }
  return groups;
}

/// [sweep]: the name, the scenario files (relative to the sweep file) and the controllers, each one the
/// catalogue has, none twice.
void read_sweep_table(io::TomlTable& sweep, SweepSpec& spec) {
  spec.name = sweep.string_or("name", spec.file.stem().string());
  spec.scenario_labels = sweep.strings("scenarios");
  if (spec.scenario_labels.empty())
    sweep.fail("scenarios", "must be a non-empty list of scenario files (strings)");
  for (const std::string& label : spec.scenario_labels) {
    const std::filesystem::path path = label;
    spec.scenarios.push_back(path.is_relative() ? spec.file.parent_path() / path : path);
  }
  const std::vector<std::string> controllers = sweep.strings("controllers");
  if (controllers.empty())
    sweep.fail("controllers", "must be a non-empty list of controller names (strings)");
  const std::vector<realtime_catalogue::ControllerInfo> catalogue = catalogue::controller_catalogue();
  std::string known;
  for (const realtime_catalogue::ControllerInfo& c : catalogue) known += (known.empty() ? "" : ", ") + c.name;
  for (const std::string& name : controllers) {
    if (std::none_of(catalogue.begin(), catalogue.end(),
                     [&](const realtime_catalogue::ControllerInfo& i) { return i.name == name; }))
      sweep.fail("controllers", "unknown controller \"" + name + "\" (known: " + known + ")");
    if (std::find(spec.controllers.begin(), spec.controllers.end(), name) != spec.controllers.end())
      sweep.fail("controllers", "\"" + name + "\" is listed twice");
    spec.controllers.push_back(name);
  }
}

/// The grid's keys (in the file's order) and the values of each.
struct GridValues {
  std::map<std::string, std::vector<sim::ScenarioOverride>> values;
  std::vector<std::string> order;
};

/// [grid]: every leaf a non-empty list of values; a controller's key names a setting of a controller the
/// sweep runs.
GridValues read_grid(io::TomlTable& root, const SweepSpec& spec) {
  GridValues out;
  std::optional<io::TomlTable> grid = root.optional_table("grid");
  if (!grid) return out;
  std::vector<std::pair<std::string, const toml::node*>> leaves;
  flatten(*grid, "", leaves);
  for (const auto& [key, node] : leaves) {
    const toml::array* list = node->as_array();
    if (list == nullptr) grid->fail(quoted(key), "must be a list of values, e.g. [1, 2, 3]");
    if (list->empty()) grid->fail(quoted(key), "is an empty list: give at least one value");
    std::vector<sim::ScenarioOverride> v;
    for (const toml::node& value : *list) {
      if (value.is_table())
        grid->fail(quoted(key), "values must be numbers, strings, booleans or arrays, not tables");
      v.emplace_back(key, value);
    }
    const std::string controller = controller_of(key);
    if (!controller.empty()) {
      if (std::find(spec.controllers.begin(), spec.controllers.end(), controller) == spec.controllers.end())
        grid->fail(quoted(key),
                   "is a setting of controller \"" + controller + "\", which sweep.controllers does not run");
      if (key.size() <= controllers_prefix.size() + controller.size() + 1)
        grid->fail(quoted(key), "names the controller's table, not one of its settings");
    }
    // "sensors.seed" (one quoted key) and sensors.seed (bare dotted keys) are two TOML keys, one path.
    if (out.values.contains(key))
      grid->fail(quoted(key), "is given twice (quoted \"a.b\" and bare a.b are the same key): give it once");
    out.values.emplace(key, std::move(v));
    out.order.push_back(key);
  }
  return out;
}

/// The sweep's dimensions: each zip group one (its keys' lists of one length, one controller's or all
/// runs'), then every other key its own, in the grid's order.
std::vector<SweepDimension> dimensions(io::TomlTable& sweep,
                                       const std::vector<std::vector<std::string>>& groups,
                                       const GridValues& grid) {
  const auto& values = grid.values;
  std::map<std::string, std::size_t> group_of;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    const std::string& first = groups[g].front();
    for (const std::string& key : groups[g]) {
      if (!values.contains(key)) sweep.fail("zip", "\"" + key + "\" is not a key of [grid]");
      if (group_of.contains(key)) sweep.fail("zip", "\"" + key + "\" is in two groups");
      if (values.at(key).size() != values.at(first).size())
        sweep.fail("zip", "the lists of \"" + first + "\" and \"" + key + "\" have different lengths (" +
                              std::to_string(values.at(first).size()) + " and " +
                              std::to_string(values.at(key).size()) + ")");
      if (controller_of(key) != controller_of(first))
        sweep.fail("zip", "\"" + key +
                              "\" belongs to another controller's table (or to the scenario) than the "
                              "group's first key: a group varies the runs of one controller, or all runs");
      group_of.emplace(key, g);
    }
  }
  std::vector<SweepDimension> out;
  std::vector<bool> placed(groups.size(), false);
  for (const std::string& key : grid.order) {
    std::vector<std::string> keys = {key};
    if (const auto g = group_of.find(key); g != group_of.end()) {
      if (placed[g->second]) continue;
      placed[g->second] = true;
      keys = groups[g->second];
    }
    SweepDimension d;
    d.keys = keys;
    d.controller = controller_of(key);
    const std::size_t n = values.at(key).size();
    for (std::size_t i = 0; i < n; ++i) {
      std::vector<sim::ScenarioOverride> point;
      for (const std::string& k : keys) point.push_back(values.at(k)[i]);
      d.points.push_back(std::move(point));
    }
    out.push_back(std::move(d));
  }
  return out;
}

}  // namespace

std::vector<std::string> SweepSpec::varied_keys() const {
  std::vector<std::string> keys;
  for (const SweepDimension& d : dimensions) keys.insert(keys.end(), d.keys.begin(), d.keys.end());
  return keys;
}

SweepSpec load_sweep_spec(const std::filesystem::path& file) {
  const toml::table document = io::parse_toml_file(file);
  io::TomlTable root(document, file.string(), "");
  SweepSpec spec;
  spec.file = file;
  io::TomlTable sweep = root.table("sweep");
  read_sweep_table(sweep, spec);
  const std::vector<std::vector<std::string>> groups = zip_groups(sweep);
  sweep.finish();
  const GridValues grid = read_grid(root, spec);
  spec.dimensions = dimensions(sweep, groups, grid);
  check_run_count(spec, false);  // before the draws
  if (std::optional<io::TomlTable> mc = root.optional_table("monte_carlo")) {
    add_monte_carlo(*mc, grid.values, spec);
    check_run_count(spec, true);
  }
  root.finish();
  return spec;
}

}  // namespace semiactive::sweep
