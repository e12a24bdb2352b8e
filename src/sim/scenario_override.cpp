#include "semiactive/sim/scenario_override.hpp"

#include <charconv>
#include <sstream>
#include <stdexcept>

namespace semiactive::sim {

namespace {

std::vector<std::string> split_key(const std::string& key) {
  std::vector<std::string> parts;
  std::string::size_type begin = 0;
  while (true) {
    const std::string::size_type dot = key.find('.', begin);
    parts.push_back(key.substr(begin, dot - begin));
    if (dot == std::string::npos) break;
    begin = dot + 1;
  }
  return parts;
}

std::optional<std::size_t> parse_index(const std::string& segment) {
  std::size_t index = 0;
  const auto [end, error] = std::from_chars(segment.data(), segment.data() + segment.size(), index);
  if (error != std::errc() || end != segment.data() + segment.size()) return std::nullopt;
  return index;
}

[[noreturn]] void override_error(const std::string& file, const std::string& key, const std::string& reason) {
  throw std::invalid_argument(file + ": " + key + ": " + reason);
}

}  // namespace

ScenarioOverride::ScenarioOverride(std::string key, const toml::node& value) : key_(std::move(key)) {
  holder_.push_back(value);
}

std::string ScenarioOverride::value_text() const {
  if (const auto* s = value().as_string()) return s->get();
  if (const auto* f = value().as_floating_point()) {
    // The shortest text that reads back as the same double (0.3, not 0.29999999999999999).
    char text[32];
    const auto end = std::to_chars(text, text + sizeof text, f->get()).ptr;
    return std::string(text, end);
  }
  std::ostringstream text;
  value().visit([&](const auto& v) { text << toml::toml_formatter{v}; });
  return text.str();
}

void apply_overrides(toml::table& document, const std::vector<ScenarioOverride>& overrides,
                     const std::string& file) {
  for (const ScenarioOverride& o : overrides) {
    const std::vector<std::string> parts = split_key(o.key());
    for (const std::string& p : parts) {
      if (p.empty()) override_error(file, o.key(), "empty segment in the dotted key");
    }
    toml::node* node = &document;
    std::string path;
    for (std::size_t i = 0; i < parts.size(); ++i) {
      const std::string& part = parts[i];
      const bool last = i + 1 == parts.size();
      if (toml::table* table = node->as_table()) {
        if (last) {
          table->insert_or_assign(part, o.value());
          break;
        }
        toml::node* child = table->get(part);
        if (child == nullptr) child = &table->insert_or_assign(part, toml::table{}).first->second;
        node = child;
      } else if (toml::array* array = node->as_array()) {
        const std::optional<std::size_t> index = parse_index(part);
        if (!index)
          override_error(
              file, o.key(),
              path + " is an array: the next segment must be an index from 0, got \"" + part + "\"");
        if (*index >= array->size())
          override_error(file, o.key(),
                         "index " + part + " is past the end of " + path + " (" +
                             std::to_string(array->size()) + " entries)");
        if (last) {
          array->replace(array->cbegin() + static_cast<std::ptrdiff_t>(*index), o.value());
          break;
        }
        node = array->get(*index);
      } else {
        override_error(file, o.key(), path + " is a value, not a table");
      }
      path += (path.empty() ? "" : ".") + part;
    }
  }
}

}  // namespace semiactive::sim
