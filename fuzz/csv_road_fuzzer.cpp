// Fuzz harness of the CSV road reader: any text is read or rejected with a RoadFileError naming the source
// and line; a road it accepts is finite and increasing in distance.
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>

#include "semiactive/road/csv_road.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream text(std::string(reinterpret_cast<const char*>(data), size));
  try {
    const semiactive::road::CsvRoad road = semiactive::road::CsvRoad::parse(text, "input.csv");
    if (road.size() < 2 || !(road.start_m() < road.end_m())) std::abort();
    for (const double x : {road.start_m(), 0.5 * (road.start_m() + road.end_m()), road.end_m()}) {
      if (!std::isfinite(road.height(semiactive::road::Track::left, x))) std::abort();
    }
  } catch (const semiactive::road::RoadFileError& e) {
    if (e.file() != "input.csv") std::abort();
  }
  return 0;
}
