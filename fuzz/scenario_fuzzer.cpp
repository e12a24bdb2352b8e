// Fuzz harness of the scenario reader: any input is read or rejected with an error naming the file; a
// scenario it accepts has a run within the stated limits and a name that stays inside the output folder.
#include <cstdlib>
#include <stdexcept>

#include "fuzz_input_file.hpp"
#include "semiactive/sim/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path file = semiactive::fuzz::input_file(data, size, "scenarios", "input.toml");
  try {
    const semiactive::sim::Scenario s = semiactive::sim::load_scenario(file);
    if (s.steps() < 1 || s.steps() > semiactive::sim::kMaxControlSteps) std::abort();
    if (s.name.find('/') != std::string::npos || s.name.starts_with(".")) std::abort();
    if (!(s.speed_mps > 0.0) || !(s.ts > 0.0)) std::abort();
  } catch (const std::exception& e) {
    if (std::string(e.what()).find(file.string()) == std::string::npos) std::abort();
  }
  return 0;
}
