#pragma once
/// A vehicle's parameters as JSON, in the layout and with the keys of the vehicle file (vehicle_file.hpp):
///   {"vehicle": {name, source}, "body": {...}, "front": {...}, "rear": {...}, "damper": {...}, "stops":
///   {...}}
/// The one JSON form of a vehicle: `semiactive model --json` and the study's manifest write it.
#include <nlohmann/json.hpp>

#include "semiactive/model/vehicle_parameters.hpp"

namespace semiactive::io {

nlohmann::json vehicle_to_json(const model::VehicleParameters& vehicle);

}  // namespace semiactive::io
