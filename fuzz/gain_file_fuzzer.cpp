// Fuzz harness of the observer gain reader: any JSON is read or rejected with an error naming the origin;
// a gain it accepts is finite and survives writing and reading back.
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "semiactive/observer_design/gain_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const nlohmann::json document = nlohmann::json::parse(data, data + size, nullptr, false);
  if (document.is_discarded()) return 0;
  try {
    const semiactive::observer::ObserverGain g =
        semiactive::observer_design::gain_from_json(document, "input.json");
    if (!g.L.allFinite() || !(g.ts > 0.0)) std::abort();
    const semiactive::observer::ObserverGain again =
        semiactive::observer_design::gain_from_json(semiactive::observer_design::gain_to_json(g), "again");
    if (again.L != g.L || again.filter_gains.size() != g.filter_gains.size()) std::abort();
  } catch (const std::invalid_argument& e) {
    if (std::string(e.what()).rfind("input.json: ", 0) != 0) std::abort();
  }
  return 0;
}
