#pragma once
// A fresh folder for a test's files under the temporary directory.
#include <filesystem>
#include <string>

namespace semiactive::testing {

/// <tmp>/semiactive_<name>, removed first if it exists, then created empty.
inline std::filesystem::path fresh_folder(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("semiactive_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace semiactive::testing
