#pragma once
// Study files for the study tests, written into a fresh temporary folder beside copies of nothing: the
// scenarios are the data folder's, named by absolute path.
#include <filesystem>
#include <fstream>
#include <string>

#include "semiactive/io/vehicle_file.hpp"

namespace semiactive::study::testing {

inline std::filesystem::path fresh_folder(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("semiactive_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// Writes `text` as <dir>/study.toml; "SCENARIOS/" in it stands for the data folder's scenarios.
inline std::filesystem::path write_study(const std::filesystem::path& dir, std::string text) {
  const std::string marker = "SCENARIOS/";
  const std::string scenarios = (io::data_directory() / "scenarios").string() + "/";
  for (std::size_t at = text.find(marker); at != std::string::npos; at = text.find(marker, at))
    text.replace(at, marker.size(), scenarios);
  std::ofstream(dir / "study.toml") << text;
  return dir / "study.toml";
}

}  // namespace semiactive::study::testing
