// Fuzz harness of the vehicle reader: any input is read or rejected with an error naming the file; a
// vehicle it accepts gives a finite, stable passive model.
#include <cstdlib>
#include <stdexcept>

#include "fuzz_input_file.hpp"
#include "semiactive/io/vehicle_file.hpp"
#include "semiactive/model/full_car_model.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path file = semiactive::fuzz::input_file(data, size, "vehicles-input", "input.toml");
  try {
    const semiactive::model::FullCarModel car(semiactive::io::load_vehicle(file));
    if (!car.A().allFinite() || !car.B1().allFinite() || !car.B2().allFinite()) std::abort();
    // The passive car dissipates: every mode decays.
    if (!(car.A().eigenvalues().real().maxCoeff() < 0.0)) std::abort();
  } catch (const std::exception& e) {
    if (std::string(e.what()).find(file.string()) == std::string::npos) std::abort();  // the file is named
  }
  return 0;
}
