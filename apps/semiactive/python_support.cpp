#include "python_support.hpp"

#include <cstdlib>
#include <vector>

#include "child_process.hpp"
#include "interrupt.hpp"
#include "semiactive/io/vehicle_file.hpp"

namespace semiactive::apps {

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char ch : s) out += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return out + "'";
}

std::optional<std::string> find_python(std::string& tried) {
  std::vector<std::string> candidates;
  if (const char* env = std::getenv("SEMIACTIVE_PYTHON"); env != nullptr && *env != '\0')
    candidates.push_back(env);
  candidates.push_back("python3");
  candidates.push_back("/usr/bin/python3");
  for (const std::string& p : candidates) {
    const ChildResult r = run_child({p, "-c", "import numpy, matplotlib"}, true);
    if (r.succeeded()) return p;
    if (interrupted()) throw CommandInterrupted("study: stopped by the user (Ctrl-C) before any run");
    tried += "\n  " + p + ": " +
             (r.outcome == ChildResult::Outcome::not_started
                  ? "not found"
                  : "cannot import numpy and matplotlib (" + r.describe() + ")");
  }
  return std::nullopt;
}

std::optional<std::string> find_python() {
  std::string tried;
  return find_python(tried);
}

std::filesystem::path python_script(const std::string& name) {
  return io::data_directory().parent_path() / "python" / name;
}

}  // namespace semiactive::apps
