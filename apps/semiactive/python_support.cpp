#include "python_support.hpp"

#include <cstdlib>
#include <vector>

#include "semiactive/io/vehicle_file.hpp"

namespace semiactive::apps {

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char ch : s) out += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return out + "'";
}

std::optional<std::string> find_python(const std::string& modules, const std::string& environment) {
  std::vector<std::string> candidates;
  if (const char* env = std::getenv("SEMIACTIVE_PYTHON"); env != nullptr && *env != '\0')
    candidates.push_back(env);
  candidates.push_back("python3");
  candidates.push_back("/usr/bin/python3");
  for (const std::string& p : candidates) {
    const std::string cmd = (environment.empty() ? "" : environment + " ") + shell_quote(p) + " -c " +
                            shell_quote("import " + modules) + " >/dev/null 2>&1";
    if (std::system(cmd.c_str()) == 0) return p;
  }
  return std::nullopt;
}

std::filesystem::path python_script(const std::string& name) {
  return io::data_directory().parent_path() / "python" / name;
}

std::filesystem::path python_module_directory() {
  return SEMIACTIVE_PYTHON_MODULE_DIR;
}

}  // namespace semiactive::apps
