#pragma once
/// A change to one key of a scenario file, applied to the parsed document before the scenario is read, so
/// that a changed value gets the same checks and error messages as a value written in the file. This is how
/// a sweep varies a scenario and a controller's settings.
#include <string>
#include <vector>

#include <toml++/toml.h>

namespace semiactive::sim {

/// One dotted key and its new value. Key segments name tables ("sensors.seed"), entries of an array of
/// tables by their index from 0 ("road.0.seed": the first [[road]]), or a controller's settings table
/// ("controllers.lpv-mpc.heave_acceleration_weight").
class ScenarioOverride {
 public:
  /// `value` is copied (any TOML value: number, string, boolean, array).
  ScenarioOverride(std::string key, const toml::node& value);

  const std::string& key() const { return key_; }
  const toml::node& value() const { return *holder_.get(0); }
  /// The value as text: strings without quotes, numbers in the shortest form that reads back the same,
  /// arrays as TOML writes them.
  std::string value_text() const;

 private:
  std::string key_;
  toml::array holder_;  ///< exactly one element: the value (toml::node itself cannot be copied)
};

/// Sets every override in `document` (creating missing tables; an existing key is replaced). Throws
/// std::invalid_argument "file: key: reason" when the key cannot be placed: an index past the end of an
/// array, a segment that is a value, not a table. Whether the key is one the scenario or the controller
/// reads, and of the right type, is for the strict reader that reads the document next.
void apply_overrides(toml::table& document, const std::vector<ScenarioOverride>& overrides,
                     const std::string& file);

}  // namespace semiactive::sim
