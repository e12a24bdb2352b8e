#include "python_support.hpp"

#include <cstdlib>
#include <vector>

#include "child_process.hpp"
#include "interrupt.hpp"
#include "semiactive/io/vehicle_file.hpp"

namespace semiactive::apps {

std::optional<std::string> find_python(std::string& tried, const std::string& modules,
                                       const std::string& environment) {
  std::vector<std::string> candidates;
  if (const char* env = std::getenv("SEMIACTIVE_PYTHON"); env != nullptr && *env != '\0')
    candidates.push_back(env);
  candidates.push_back("python3");
  candidates.push_back("/usr/bin/python3");
  for (const std::string& p : candidates) {
    std::vector<std::string> changes;
    if (!environment.empty()) changes.push_back(environment);
    const ChildResult r = run_child({p, "-c", "import " + modules}, true, changes);
    if (r.succeeded()) return p;
    if (interrupted()) throw CommandInterrupted("stopped by the user (Ctrl-C) while looking for python3");
    tried += "\n  " + p + ": " +
             (r.outcome == ChildResult::Outcome::not_started
                  ? "not found"
                  : "cannot import " + modules + " (" + r.describe() + ")");
  }
  return std::nullopt;
}

std::optional<std::string> find_python(const std::string& modules, const std::string& environment) {
  std::string tried;
  return find_python(tried, modules, environment);
}

std::filesystem::path python_script(const std::string& name) {
  return io::data_directory().parent_path() / "python" / name;
}

std::filesystem::path python_module_directory() {
  // An installed program imports the module installed with it (the same prefix), a program run from its
  // build tree the one built beside it.
  if (auto installed = io::installed_beside_program(SEMIACTIVE_PYTHON_FROM_PROGRAM, "semiactive"))
    return *installed;
  return SEMIACTIVE_PYTHON_MODULE_DIR;
}

}  // namespace semiactive::apps
