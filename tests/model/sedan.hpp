#pragma once
// The sedan of data/vehicles/sedan.toml, for the model tests.
#include "semiactive/io/vehicle_file.hpp"
#include "semiactive/model/full_car_model.hpp"

namespace semiactive::testing {
inline model::VehicleParameters sedan_parameters() {
  return io::load_vehicle(io::data_directory() / "vehicles" / "sedan.toml");
}
}  // namespace semiactive::testing
