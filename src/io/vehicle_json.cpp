#include "semiactive/io/vehicle_json.hpp"

namespace semiactive::io {

namespace {
nlohmann::json axle_json(const model::AxleParameters& a) {
  return {{"unsprung_mass", a.unsprung_mass},
          {"spring_stiffness", a.spring_stiffness},
          {"nominal_damping", a.nominal_damping},
          {"tyre_stiffness", a.tyre_stiffness}};
}
}  // namespace

nlohmann::json vehicle_to_json(const model::VehicleParameters& v) {
  return {{"vehicle", {{"name", v.name}, {"source", v.source}}},
          {"body",
           {{"sprung_mass", v.sprung_mass},
            {"roll_inertia", v.roll_inertia},
            {"pitch_inertia", v.pitch_inertia},
            {"cog_to_front_axle", v.lf},
            {"cog_to_rear_axle", v.lr},
            {"front_half_track", v.tf},
            {"rear_half_track", v.tr}}},
          {"front", axle_json(v.front)},
          {"rear", axle_json(v.rear)},
          {"damper",
           {{"c_min", v.damper.c_min},
            {"c_max", v.damper.c_max},
            {"time_constant", v.damper.time_constant},
            {"travel_limit", v.damper.travel_limit}}},
          {"stops", {{"stiffness", v.stops.stiffness}, {"progression", v.stops.progression}}}};
}

}  // namespace semiactive::io
