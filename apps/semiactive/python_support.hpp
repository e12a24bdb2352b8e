#pragma once
/// Shared by the commands that run a script of python/ for their figures (study, sweep).
#include <filesystem>
#include <optional>
#include <string>

namespace semiactive::apps {

/// `s` quoted for /bin/sh.
std::string shell_quote(const std::string& s);

/// The first interpreter that imports numpy and matplotlib: $SEMIACTIVE_PYTHON, python3, /usr/bin/python3
/// (Debian's python3-matplotlib lives with the system interpreter, which a pyenv shim may hide).
std::optional<std::string> find_python();

/// python/<name> of the source tree.
std::filesystem::path python_script(const std::string& name);

}  // namespace semiactive::apps
