#include "semiactive/io/vehicle_file.hpp"

#include <cstdlib>

#include "semiactive/io/toml_table.hpp"

namespace semiactive::io {

namespace {
model::AxleParameters read_axle(TomlTable t) {
  model::AxleParameters a;
  a.unsprung_mass = t.number("unsprung_mass");
  a.spring_stiffness = t.number("spring_stiffness");
  a.nominal_damping = t.number("nominal_damping");
  a.tyre_stiffness = t.number("tyre_stiffness");
  t.finish();
  return a;
}
}  // namespace

model::VehicleParameters load_vehicle(const std::filesystem::path& file) {
  return parse_vehicle(parse_toml_file(file), file.string());
}

model::VehicleParameters parse_vehicle(const toml::table& document, const std::string& file) {
  TomlTable root(document, file, "");
  model::VehicleParameters p;

  TomlTable vehicle = root.table("vehicle");
  p.name = vehicle.string("name");
  p.source = vehicle.string("source");
  vehicle.finish();

  TomlTable body = root.table("body");
  p.sprung_mass = body.number("sprung_mass");
  p.roll_inertia = body.number("roll_inertia");
  p.pitch_inertia = body.number("pitch_inertia");
  p.lf = body.number("cog_to_front_axle");
  p.lr = body.number("cog_to_rear_axle");
  p.tf = body.number("front_half_track");
  p.tr = body.number("rear_half_track");
  body.finish();

  p.front = read_axle(root.table("front"));
  p.rear = read_axle(root.table("rear"));

  TomlTable damper = root.table("damper");
  p.damper.c_min = damper.number("c_min");
  p.damper.c_max = damper.number("c_max");
  p.damper.time_constant = damper.number("time_constant");
  p.damper.travel_limit = damper.number("travel_limit");
  damper.finish();
  if (auto stops = root.optional_table("stops")) {
    p.stops.stiffness = stops->number_or("stiffness", p.stops.stiffness);
    p.stops.progression = stops->number_or("progression", p.stops.progression);
    stops->finish();
  }
  root.finish();

  model::validate(p, file);
  return p;
}

std::filesystem::path data_directory() {
  if (const char* env = std::getenv("SEMIACTIVE_DATA_DIR"); env != nullptr && *env != '\0') return env;
  // The install tree keeps the data at a fixed place from the program (bin/ -> share/semiactive/data):
  // an installed program needs neither the source tree nor the environment.
  if (auto installed = installed_beside_program(SEMIACTIVE_DATA_FROM_PROGRAM)) return *installed;
  return SEMIACTIVE_DATA_DIR;
}

std::optional<std::filesystem::path> installed_beside_program(const std::filesystem::path& from_program,
                                                              const std::filesystem::path& marker) {
  std::error_code error;
  const std::filesystem::path program = std::filesystem::read_symlink("/proc/self/exe", error);
  if (error) return std::nullopt;
  const std::filesystem::path installed = (program.parent_path() / from_program).lexically_normal();
  if (!std::filesystem::is_directory(marker.empty() ? installed : installed / marker, error))
    return std::nullopt;
  return installed;
}

}  // namespace semiactive::io
