#pragma once
// Sweep and scenario files for the sweep tests, written into a fresh temporary folder.
#include <filesystem>
#include <fstream>
#include <string>

#include "../support/fresh_folder.hpp"
#include "semiactive/io/vehicle_file.hpp"

namespace semiactive::sweep::testing {

using semiactive::testing::fresh_folder;

inline void write(const std::filesystem::path& file, const std::string& text) {
  std::ofstream(file) << text;
}

/// Two 1 s scenarios, true state, noisy sensors: "bumps.toml" (a bump under the left wheels) and
/// "iso.toml" (an ISO C road).
inline void write_scenarios(const std::filesystem::path& dir) {
  const std::string vehicle = (io::data_directory() / "vehicles" / "sedan.toml").string();
  const std::string common = "vehicle = \"" + vehicle +
                             "\"\nduration = 1.0\n\n[sensors]\nacceleration_noise = 0.05\n"
                             "position_noise = 0.0005\nseed = 1\n\n";
  write(dir / "bumps.toml", "[scenario]\nname = \"bumps\"\nspeed_kmh = 72.0\n" + common +
                                "[[road]]\ntype = \"bump\"\nstart = 2.0\nlength = 5.0\nheight = 0.05\n"
                                "tracks = \"left\"\n");
  write(dir / "iso.toml", "[scenario]\nname = \"iso\"\nspeed_kmh = 50.0\n" + common +
                              "[[road]]\ntype = \"iso\"\nclass = \"C\"\nlength = 120.0\nseed = 3\n");
}

}  // namespace semiactive::sweep::testing
