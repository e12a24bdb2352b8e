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
  for (const realtime_catalogue::ControllerInfo& c : catalogue::controller_catalogue()) {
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
  if (std::filesystem::exists(folder, error)) {
    if (!std::filesystem::is_directory(folder, error))
      throw std::invalid_argument(option + ": " + folder.string() + " exists and is not a directory");
    return;
  }
  // Only the folder named is made: a missing parent is a typo more often than a wish.
  const std::filesystem::path parent = folder.has_parent_path() ? folder.parent_path() : ".";
  if (!std::filesystem::is_directory(parent, error))
    throw std::invalid_argument(option + ": " + folder.string() + ": its parent folder " + parent.string() +
                                " does not exist (create it first: mkdir -p " + parent.string() + ")");
}

}  // namespace semiactive::apps
