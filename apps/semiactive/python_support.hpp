#pragma once
/// Shared by the commands that run a script of python/ for their figures (study, sweep).
#include <filesystem>
#include <optional>
#include <string>

namespace semiactive::apps {

/// The first interpreter that imports `modules` (a Python import list): $SEMIACTIVE_PYTHON, python3,
/// /usr/bin/python3 (Debian's python3-* packages live with the system interpreter, which a pyenv shim may
/// hide). `environment` (one NAME=value, not shell text; may be empty) is set for the check, as the caller
/// sets it for the run (run_child's `environment`). `tried` says what each candidate did: not found, or
/// found without the modules.
/// @throws CommandInterrupted (interrupt.hpp) when Ctrl-C lands during the search.
std::optional<std::string> find_python(std::string& tried, const std::string& modules = "numpy, matplotlib",
                                       const std::string& environment = "");
std::optional<std::string> find_python(const std::string& modules = "numpy, matplotlib",
                                       const std::string& environment = "");

/// The folder of the `semiactive` Python module of this program: the one installed with it (its prefix's
/// SEMIACTIVE_PYTHON_INSTALL_DIR) for an installed program, else the one built beside it (build/python).
std::filesystem::path python_module_directory();

/// python/<name> of the source tree.
std::filesystem::path python_script(const std::string& name);

}  // namespace semiactive::apps
