#include "argument_checks.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include "semiactive/catalogue/controller_factory.hpp"

namespace semiactive::apps {

void check_controller_names(const std::vector<std::string>& names, const std::string& option) {
  std::vector<std::string> known;
  std::string list;
  for (const catalogue::ControllerInfo& c : catalogue::controller_catalogue()) {
    known.push_back(c.name);
    list += (list.empty() ? "" : ", ") + c.name;
  }
  if (names.empty()) throw std::invalid_argument(option + ": names no controller (known: " + list + ")");
  std::set<std::string> seen;
  for (const std::string& name : names) {
    if (name.empty())
      throw std::invalid_argument(option + ": an empty controller name (a stray comma?); known: " + list);
    if (std::find(known.begin(), known.end(), name) == known.end())
      throw std::invalid_argument(option + ": no controller named '" + name + "' (known: " + list + ")");
    if (!seen.insert(name).second) throw std::invalid_argument(option + ": '" + name + "' is given twice");
  }
}

void check_output_folder(const std::filesystem::path& folder, const std::string& option) {
  std::error_code error;
  if (std::filesystem::exists(folder, error) && !std::filesystem::is_directory(folder, error))
    throw std::invalid_argument(option + ": " + folder.string() + " exists and is not a directory");
}

std::vector<std::string> non_finite_fields(const nlohmann::json& j, const std::string& path) {
  std::vector<std::string> found;
  if (j.is_null() || (j.is_number_float() && !std::isfinite(j.get<double>()))) {
    found.push_back(path.empty() ? "(root)" : path);
  } else if (j.is_object()) {
    for (const auto& [key, value] : j.items()) {
      for (std::string& f : non_finite_fields(value, path.empty() ? key : path + "." + key))
        found.push_back(std::move(f));
    }
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) {
      for (std::string& f : non_finite_fields(j[i], path + "[" + std::to_string(i) + "]"))
        found.push_back(std::move(f));
    }
  }
  return found;
}

void require_finite_results(const nlohmann::json& j, const std::string& what) {
  const std::vector<std::string> bad = non_finite_fields(j);
  if (bad.empty()) return;
  std::string list;
  for (std::size_t i = 0; i < bad.size() && i < 8; ++i) list += (i ? ", " : "") + bad[i];
  if (bad.size() > 8) list += ", ... (" + std::to_string(bad.size()) + " in all)";
  throw std::runtime_error(what + ": results are not finite (NaN or Inf): " + list);
}

}  // namespace semiactive::apps
