#include "semiactive/io/toml_table.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace semiactive::io {

namespace {
std::string type_name(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a number";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    default:
      return "a date or time";
  }
}
}  // namespace

namespace {

std::string syntax_error(const std::string& name, const toml::parse_error& e) {
  std::ostringstream message;
  message << name << ":" << e.source().begin.line << ":" << e.source().begin.column
          << ": TOML syntax error: " << e.description();
  return message.str();
}

}  // namespace

toml::table parse_toml_file(const std::filesystem::path& file) {
  if (!std::filesystem::exists(file)) throw std::runtime_error(file.string() + ": file not found");
  // A directory or a device would read as an empty document ("missing key"): say what it is instead.
  if (!std::filesystem::is_regular_file(file))
    throw std::runtime_error(file.string() + ": not a regular file (a directory or a device)");
  try {
    return toml::parse_file(file.string());
  } catch (const toml::parse_error& e) {
    throw std::runtime_error(syntax_error(file.string(), e));
  }
}

toml::table parse_toml_text(std::string_view text, const std::string& name) {
  try {
    return toml::parse(text, std::string_view(name));
  } catch (const toml::parse_error& e) {
    throw std::invalid_argument(syntax_error(name, e));
  }
}

TomlTable::TomlTable(const toml::table& table, std::string file, std::string path)
    : table_(&table), file_(std::move(file)), path_(std::move(path)) {}

std::string TomlTable::key_path(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

void TomlTable::fail(std::string_view key, std::string_view reason) const {
  throw std::invalid_argument(file_ + ": " + key_path(key) + ": " + std::string(reason));
}

void TomlTable::ask(std::string_view key, AskedKey::Default fallback) const {
  for (AskedKey& a : asked_) {
    if (a.key == key) {
      if (!std::holds_alternative<std::monostate>(fallback)) a.fallback = std::move(fallback);
      return;
    }
  }
  asked_.push_back({std::string(key), std::move(fallback)});
}

bool TomlTable::has(std::string_view key) const {
  ask(key);
  return table_->contains(key);
}

std::vector<std::string> TomlTable::keys() const {
  std::vector<std::string> k;
  for (const auto& [key, node] : *table_) k.emplace_back(key.str());
  return k;
}

const toml::node& TomlTable::require(std::string_view key) {
  ask(key);
  const toml::node* node = table_->get(key);
  if (node == nullptr) fail(key, "missing key");
  read_.emplace(key);
  return *node;
}

double TomlTable::number(std::string_view key) {
  const toml::node& node = require(key);
  double value = 0.0;
  if (const auto* f = node.as_floating_point()) {
    value = f->get();
  } else if (const auto* i = node.as_integer()) {
    value = static_cast<double>(i->get());
  } else {
    fail(key, "must be a number, got " + type_name(node));
  }
  if (!std::isfinite(value)) fail(key, "must be finite");
  return value;
}

double TomlTable::number_or(std::string_view key, double fallback) {
  ask(key, fallback);
  return has(key) ? number(key) : fallback;
}

std::int64_t TomlTable::integer(std::string_view key) {
  const toml::node& node = require(key);
  const auto* i = node.as_integer();
  if (i == nullptr) fail(key, "must be an integer, got " + type_name(node));
  return i->get();
}

std::int64_t TomlTable::integer_or(std::string_view key, std::int64_t fallback) {
  ask(key, fallback);
  return has(key) ? integer(key) : fallback;
}

std::string TomlTable::string(std::string_view key) {
  const toml::node& node = require(key);
  const auto* s = node.as_string();
  if (s == nullptr) fail(key, "must be a string, got " + type_name(node));
  return s->get();
}

std::string TomlTable::string_or(std::string_view key, std::string fallback) {
  ask(key, fallback);
  return has(key) ? string(key) : fallback;
}

bool TomlTable::boolean_or(std::string_view key, bool fallback) {
  ask(key, fallback);
  if (!has(key)) return fallback;
  const toml::node& node = require(key);
  const auto* b = node.as_boolean();
  if (b == nullptr) fail(key, "must be true or false, got " + type_name(node));
  return b->get();
}

std::vector<double> TomlTable::numbers(std::string_view key) {
  const toml::node& node = require(key);
  const auto* array = node.as_array();
  if (array == nullptr) fail(key, "must be an array of numbers, got " + type_name(node));
  std::vector<double> values;
  for (std::size_t i = 0; i < array->size(); ++i) {
    const toml::node& item = *array->get(i);
    if (const auto* f = item.as_floating_point()) {
      values.push_back(f->get());
    } else if (const auto* n = item.as_integer()) {
      values.push_back(static_cast<double>(n->get()));
    } else {
      fail(key, "element " + std::to_string(i) + " must be a number, got " + type_name(item));
    }
    if (!std::isfinite(values.back())) fail(key, "element " + std::to_string(i) + " must be finite");
  }
  return values;
}

std::vector<std::string> TomlTable::strings(std::string_view key) {
  const toml::node& node = require(key);
  const auto* array = node.as_array();
  if (array == nullptr) fail(key, "must be an array of strings, got " + type_name(node));
  std::vector<std::string> values;
  for (std::size_t i = 0; i < array->size(); ++i) {
    const toml::node& item = *array->get(i);
    const auto* s = item.as_string();
    if (s == nullptr) fail(key, "element " + std::to_string(i) + " must be a string, got " + type_name(item));
    values.push_back(s->get());
  }
  return values;
}

std::vector<std::string> TomlTable::strings_or(std::string_view key, std::vector<std::string> fallback) {
  return has(key) ? strings(key) : fallback;
}

TomlTable TomlTable::table(std::string_view key) {
  const toml::node& node = require(key);
  const auto* t = node.as_table();
  if (t == nullptr) fail(key, "must be a table, got " + type_name(node));
  return TomlTable(*t, file_, key_path(key));
}

std::optional<TomlTable> TomlTable::optional_table(std::string_view key) {
  if (!has(key)) return std::nullopt;
  return table(key);
}

std::vector<TomlTable> TomlTable::tables(std::string_view key) {
  const toml::node& node = require(key);
  const auto* array = node.as_array();
  if (array == nullptr || !array->is_array_of_tables())
    fail(key, "must be an array of tables ([[" + std::string(key) + "]])");
  std::vector<TomlTable> result;
  for (std::size_t i = 0; i < array->size(); ++i) {
    result.emplace_back(*array->get(i)->as_table(), file_, key_path(key) + "[" + std::to_string(i) + "]");
  }
  return result;
}

const toml::node& TomlTable::value(std::string_view key) {
  return require(key);
}

void TomlTable::finish() const {
  for (const auto& [key, node] : *table_) {
    if (!read_.contains(key.str())) fail(key.str(), "unknown key");
  }
}

}  // namespace semiactive::io
