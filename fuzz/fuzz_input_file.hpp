#pragma once
// The readers under fuzzing take a file name: each input is written to one file of a folder private to
// the process, beside links to the shipped data, so that a scenario's relative paths
// ("../vehicles/sedan.toml") resolve as they do in data/.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "semiactive/io/vehicle_file.hpp"

namespace semiactive::fuzz {

/// The folder private to this process.
inline std::filesystem::path root_of_process() {
  return std::filesystem::temp_directory_path() / ("semiactive-fuzz-" + std::to_string(::getpid()));
}

/// Writes the input to <private folder>/<subfolder>/<name> and returns that path.
inline std::filesystem::path input_file(const std::uint8_t* data, std::size_t size,
                                        const std::string& subfolder, const std::string& name) {
  static const std::filesystem::path root = [] {
    const std::filesystem::path r = root_of_process();
    std::filesystem::create_directories(r);
    const std::filesystem::path data_dir = io::data_directory();
    for (const char* folder : {"vehicles", "roads", "observers", "qp"}) {
      std::error_code error;
      std::filesystem::create_directory_symlink(data_dir / folder, r / folder, error);
    }
    // libFuzzer ends a bounded run with exit(): the folder goes with the process.
    std::atexit([] {
      std::error_code error;
      std::filesystem::remove_all(root_of_process(), error);
    });
    return r;
  }();
  const std::filesystem::path folder = root / subfolder;
  std::filesystem::create_directories(folder);
  const std::filesystem::path file = folder / name;
  std::ofstream(file, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return file;
}

}  // namespace semiactive::fuzz
