#pragma once
/// Strict reading of TOML configuration: every key is required unless read with a default, every key
/// present must be read (an unknown key is an error), and every error names the file, the key and the
/// reason: "data/vehicles/sedan.toml: body.sprung_mass: must be a number, got a string".
#include <cstdint>
#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include <toml++/toml.h>

namespace semiactive::io {

/// Parses a TOML file; throws std::runtime_error with the file, line and reason on a missing file or a
/// syntax error.
toml::table parse_toml_file(const std::filesystem::path& file);
/// Parses a TOML text handed over in memory (a settings string of the C interface); `name` stands for the
/// file in errors. Throws std::invalid_argument "name:line:column: TOML syntax error: reason".
toml::table parse_toml_text(std::string_view text, const std::string& name);

/// A view of one table of a parsed file that remembers which keys were read.
class TomlTable {
 public:
  /// A key the reader asked for: read (required), read with a default (the *_or readers), or only tested
  /// with has(). What a reader asks of an empty table is the list of the keys it accepts, with their
  /// defaults: no second list to keep in step with the reader.
  struct AskedKey {
    std::string key;
    /// The default it was read with; monostate when it is required or was only tested with has().
    using Default = std::variant<std::monostate, double, std::int64_t, std::string, bool>;
    Default fallback;
  };

  /// `path` is the dotted name of the table in the file ("" for the root).
  TomlTable(const toml::table& table, std::string file, std::string path);

  bool has(std::string_view key) const;
  std::vector<std::string> keys() const;  ///< the table's keys, in file order
  double number(std::string_view key);    ///< integer or float
  double number_or(std::string_view key, double fallback);
  std::int64_t integer(std::string_view key);
  std::int64_t integer_or(std::string_view key, std::int64_t fallback);
  std::string string(std::string_view key);
  std::string string_or(std::string_view key, std::string fallback);
  bool boolean_or(std::string_view key, bool fallback);
  std::vector<double> numbers(std::string_view key);       ///< array of numbers
  std::vector<std::string> strings(std::string_view key);  ///< array of strings
  std::vector<std::string> strings_or(std::string_view key, std::vector<std::string> fallback);
  TomlTable table(std::string_view key);
  std::optional<TomlTable> optional_table(std::string_view key);
  std::vector<TomlTable> tables(std::string_view key);  ///< array of tables ([[key]])
  /// Any value as parsed, for one whose type the caller checks: a value that takes the type of the key it
  /// stands for (a sweep's grid values), or a key that may hold a value or a table.
  const toml::node& value(std::string_view key);

  /// Throws when the table holds a key that was never read.
  void finish() const;
  /// Throws std::invalid_argument "file: path.key: reason".
  [[noreturn]] void fail(std::string_view key, std::string_view reason) const;

  const std::string& file() const { return file_; }
  std::string key_path(std::string_view key) const;
  /// Every key asked for so far, in the order first asked (keys of sub-tables are their own tables').
  const std::vector<AskedKey>& asked() const { return asked_; }

 private:
  const toml::node& require(std::string_view key);
  /// Notes `key` (once) and, when given, the default it is read with.
  void ask(std::string_view key, AskedKey::Default fallback = {}) const;
  const toml::table* table_;
  std::string file_;
  std::string path_;
  std::set<std::string, std::less<>> read_;
  mutable std::vector<AskedKey> asked_;  ///< has() is const, and asks too
};

}  // namespace semiactive::io
