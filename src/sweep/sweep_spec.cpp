#include "semiactive/sweep/sweep_spec.hpp"

#include <algorithm>
#include <map>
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
void flatten(const toml::table& table, const std::string& prefix,
             std::vector<std::pair<std::string, const toml::node*>>& leaves) {
  for (const auto& [key, node] : table) {
    const std::string path = prefix.empty() ? std::string(key.str()) : prefix + "." + std::string(key.str());
    if (const toml::table* sub = node.as_table()) {
      flatten(*sub, path, leaves);
    } else {
      leaves.emplace_back(path, &node);
    }
  }
}

[[noreturn]] void fail(const std::string& file, const std::string& key, const std::string& reason) {
  throw std::invalid_argument(file + ": " + key + ": " + reason);
}

std::string quoted(const std::string& key) {
  return "grid.\"" + key + "\"";
}

/// The parameters of [monte_carlo.parameters]: bare dotted keys make nested tables, so a parameter is the
/// first table down a path that has a "distribution".
void monte_carlo_leaves(const toml::table& table, const std::string& prefix,
                        std::vector<std::pair<std::string, const toml::table*>>& leaves,
                        const std::string& f) {
  for (const auto& [key, node] : table) {
    const std::string path = prefix.empty() ? std::string(key.str()) : prefix + "." + std::string(key.str());
    const toml::table* sub = node.as_table();
    if (sub == nullptr)
      fail(f, "monte_carlo.parameters.\"" + path + "\"",
           "must be a table { distribution = \"uniform\" | \"normal\" | \"choice\", ... }");
    if (sub->contains("distribution")) {
      leaves.emplace_back(path, sub);
    } else {
      monte_carlo_leaves(*sub, path, leaves, f);
    }
  }
}

/// [monte_carlo]: one more dimension, `samples` points drawn from the seed.
void add_monte_carlo(const toml::table& document,
                     const std::map<std::string, std::vector<sim::ScenarioOverride>>& grid, SweepSpec& spec) {
  if (!document["monte_carlo"]) return;
  const std::string f = spec.file.string();
  const toml::table* mc = document["monte_carlo"].as_table();
  if (mc == nullptr) fail(f, "monte_carlo", "must be a table");
  for (const auto& [key, node] : *mc) {
    if (key != "samples" && key != "seed" && key != "parameters")
      fail(f, "monte_carlo." + std::string(key.str()), "unknown key (expected samples, seed, parameters)");
  }
  const auto samples = (*mc)["samples"].value<std::int64_t>();
  if (!samples || *samples < 1) fail(f, "monte_carlo.samples", "must be an integer >= 1");
  const auto seed = (*mc)["seed"].value<std::int64_t>();
  if (!seed || *seed < 0) fail(f, "monte_carlo.seed", "must be an integer >= 0");
  const toml::table* parameters = (*mc)["parameters"].as_table();
  if (parameters == nullptr || parameters->empty())
    fail(f, "monte_carlo.parameters", "must be a table of key = { distribution = ... }");
  std::vector<std::pair<std::string, const toml::table*>> leaves;
  monte_carlo_leaves(*parameters, "", leaves, f);
  SweepDimension d;
  std::vector<MonteCarloParameter> drawn;
  for (const auto& [key, table] : leaves) {
    const std::string where = "monte_carlo.parameters.\"" + key + "\"";
    if (grid.contains(key)) fail(f, where, "is also a key of [grid]: a key is varied by one of them");
    const std::string controller = controller_of(key);
    if (!controller.empty() &&
        std::find(spec.controllers.begin(), spec.controllers.end(), controller) == spec.controllers.end())
      fail(f, where,
           "is a setting of controller \"" + controller + "\", which sweep.controllers does not run");
    if (!d.keys.empty() && controller != d.controller)
      fail(f, where,
           "belongs to another controller's table (or to the scenario) than \"" + d.keys.front() +
               "\": the samples vary the runs of one controller, or all runs");
    d.controller = controller;
    d.keys.push_back(key);
    drawn.push_back(parse_monte_carlo_parameter(key, *table, f));
  }
  spec.monte_carlo_samples = static_cast<std::size_t>(*samples);
  spec.monte_carlo_seed = static_cast<std::uint64_t>(*seed);
  d.points = draw_monte_carlo(drawn, spec.monte_carlo_samples, spec.monte_carlo_seed);
  spec.dimensions.push_back(std::move(d));
}

}  // namespace

std::vector<std::string> SweepSpec::varied_keys() const {
  std::vector<std::string> keys;
  for (const SweepDimension& d : dimensions) keys.insert(keys.end(), d.keys.begin(), d.keys.end());
  return keys;
}

SweepSpec load_sweep_spec(const std::filesystem::path& file) {
  const toml::table document = io::parse_toml_file(file);
  SweepSpec spec;
  spec.file = file;
  const std::string f = file.string();

  for (const auto& [key, node] : document) {
    if (key != "sweep" && key != "grid" && key != "monte_carlo")
      fail(f, std::string(key.str()), "unknown table (expected [sweep], [grid] and [monte_carlo])");
  }
  const toml::table* sweep = document["sweep"].as_table();
  if (sweep == nullptr) fail(f, "sweep", "missing table [sweep]");
  for (const auto& [key, node] : *sweep) {
    if (key != "name" && key != "scenarios" && key != "controllers" && key != "zip")
      fail(f, "sweep." + std::string(key.str()), "unknown key (expected name, scenarios, controllers, zip)");
  }
  if (document["grid"] && !document["grid"].is_table()) fail(f, "grid", "must be a table of key = [values]");
  spec.name = file.stem().string();
  if (document["sweep"]["name"]) {
    const auto name = document["sweep"]["name"].value<std::string>();
    if (!name) fail(f, "sweep.name", "must be a string");
    spec.name = *name;
  }
  const toml::array* scenarios = document["sweep"]["scenarios"].as_array();
  if (scenarios == nullptr || scenarios->empty() || !scenarios->is_homogeneous(toml::node_type::string))
    fail(f, "sweep.scenarios", "must be a non-empty list of scenario files (strings)");
  for (const toml::node& s : *scenarios) {
    const std::string label = s.as_string()->get();
    const std::filesystem::path path = label;
    spec.scenario_labels.push_back(label);
    spec.scenarios.push_back(path.is_relative() ? file.parent_path() / path : path);
  }
  const toml::array* controllers = document["sweep"]["controllers"].as_array();
  if (controllers == nullptr || controllers->empty() || !controllers->is_homogeneous(toml::node_type::string))
    fail(f, "sweep.controllers", "must be a non-empty list of controller names (strings)");
  const std::vector<catalogue::ControllerInfo> catalogue = catalogue::controller_catalogue();
  std::string known;
  for (const catalogue::ControllerInfo& c : catalogue) known += (known.empty() ? "" : ", ") + c.name;
  for (const toml::node& c : *controllers) {
    const std::string name = c.as_string()->get();
    if (std::none_of(catalogue.begin(), catalogue.end(),
                     [&](const catalogue::ControllerInfo& i) { return i.name == name; }))
      fail(f, "sweep.controllers", "unknown controller \"" + name + "\" (known: " + known + ")");
    if (std::find(spec.controllers.begin(), spec.controllers.end(), name) != spec.controllers.end())
      fail(f, "sweep.controllers", "\"" + name + "\" is listed twice");
    spec.controllers.push_back(name);
  }

  // The grid's keys and their values.
  std::vector<std::pair<std::string, const toml::node*>> leaves;
  if (const toml::table* grid = document["grid"].as_table()) flatten(*grid, "", leaves);
  std::map<std::string, std::vector<sim::ScenarioOverride>> values;
  std::vector<std::string> order;
  for (const auto& [key, node] : leaves) {
    const toml::array* list = node->as_array();
    if (list == nullptr) fail(f, quoted(key), "must be a list of values, e.g. [1, 2, 3]");
    if (list->empty()) fail(f, quoted(key), "is an empty list: give at least one value");
    std::vector<sim::ScenarioOverride> v;
    for (const toml::node& value : *list) {
      if (value.is_table())
        fail(f, quoted(key), "values must be numbers, strings, booleans or arrays, not tables");
      v.emplace_back(key, value);
    }
    const std::string controller = controller_of(key);
    if (!controller.empty()) {
      if (std::find(spec.controllers.begin(), spec.controllers.end(), controller) == spec.controllers.end())
        fail(f, quoted(key),
             "is a setting of controller \"" + controller + "\", which sweep.controllers does not run");
      if (key.size() <= controllers_prefix.size() + controller.size() + 1)
        fail(f, quoted(key), "names the controller's table, not one of its settings");
    }
    values.emplace(key, std::move(v));
    order.push_back(key);
  }

  // Zip groups first, then every other key as its own dimension.
  std::map<std::string, std::size_t> group_of;
  std::vector<std::vector<std::string>> groups;
  if (document["sweep"]["zip"]) {
    const toml::array* zip = document["sweep"]["zip"].as_array();
    if (zip == nullptr) fail(f, "sweep.zip", "must be a list of lists of grid keys");
    for (const toml::node& g : *zip) {
      const toml::array* group = g.as_array();
      if (group == nullptr || group->size() < 2 || !group->is_homogeneous(toml::node_type::string))
        fail(f, "sweep.zip", "each group must be a list of at least two grid keys (strings)");
      std::vector<std::string> keys;
      for (const toml::node& k : *group) {
        const std::string key = k.as_string()->get();
        if (!values.contains(key)) fail(f, "sweep.zip", "\"" + key + "\" is not a key of [grid]");
        if (group_of.contains(key)) fail(f, "sweep.zip", "\"" + key + "\" is in two groups");
        if (values.at(key).size() != values.at(group->get(0)->as_string()->get()).size())
          fail(f, "sweep.zip",
               "the lists of \"" + group->get(0)->as_string()->get() + "\" and \"" + key +
                   "\" have different lengths (" +
                   std::to_string(values.at(group->get(0)->as_string()->get()).size()) + " and " +
                   std::to_string(values.at(key).size()) + ")");
        if (controller_of(key) != controller_of(group->get(0)->as_string()->get()))
          fail(f, "sweep.zip",
               "\"" + key +
                   "\" belongs to another controller's table (or to the scenario) than the "
                   "group's first key: a group varies the runs of one controller, or all runs");
        group_of.emplace(key, groups.size());
        keys.push_back(key);
      }
      groups.push_back(std::move(keys));
    }
  }
  std::vector<bool> placed(groups.size(), false);
  for (const std::string& key : order) {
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
    spec.dimensions.push_back(std::move(d));
  }
  add_monte_carlo(document, values, spec);
  return spec;
}

}  // namespace semiactive::sweep
