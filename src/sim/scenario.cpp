#include "semiactive/sim/scenario.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "semiactive/catalogue/controller_factory.hpp"
#include "semiactive/control_setup/physical_ranges.hpp"
#include "semiactive/io/vehicle_file.hpp"
#include "semiactive/road/crg_reader.hpp"

namespace semiactive::sim {

namespace {

road::TrackSelection parse_tracks(io::TomlTable& t) {
  const std::string tracks = t.string_or("tracks", "both");
  if (tracks == "both") return road::TrackSelection::both;
  if (tracks == "left") return road::TrackSelection::left;
  if (tracks == "right") return road::TrackSelection::right;
  t.fail("tracks", "must be \"both\", \"left\" or \"right\", got \"" + tracks + "\"");
}

/// The file key of the field a road::validate message names ("road segment 'bump': length_m must be ..."):
/// the settings' names carry their unit (length_m), the file's keys do not (length).
std::string segment_key(const std::string& message) {
  const std::size_t colon = message.find("': ");
  if (colon == std::string::npos) return "type";
  std::string field = message.substr(colon + 3, message.find(' ', colon + 3) - colon - 3);
  if (field == "road_class") return "class";
  if (field == "path") return "file";
  if (field.size() > 2 && field.ends_with("_m")) field.resize(field.size() - 2);
  return field;
}

/// A number as a message shows it (%g: 1e-08, 5e+06).
std::string number_text(double v) {
  std::ostringstream text;
  text << v;
  return text.str();
}

/// Payloads compound (each is the plant's car for the whole run): together they must stay within the
/// limits of one, and give a physical car.
void check_payloads(const Scenario& s, const std::filesystem::path& file) {
  double factor = 1.0, shift = 0.0;
  for (std::size_t i = 0; i < s.faults.size(); ++i) {
    const Fault& f = s.faults[i];
    if (f.kind != FaultKind::payload) continue;
    factor *= 1.0 + f.mass_change;
    shift += f.cog_shift_m;
    const std::string key = file.string() + ": fault[" + std::to_string(i) + "].";
    if (!(std::fabs(factor - 1.0) <= kMaxPayloadChange))
      throw std::invalid_argument(key +
                                  "mass_change: with the payloads before it the sprung mass changes by " +
                                  number_text(100.0 * (factor - 1.0)) + " %, beyond the +-" +
                                  number_text(100.0 * kMaxPayloadChange) + " % of one payload");
    if (!(std::fabs(shift) <= kMaxPayloadShiftM))
      throw std::invalid_argument(key + "cog_shift: with the payloads before it the CoG moves by " +
                                  number_text(shift) + " m, beyond the +-" + number_text(kMaxPayloadShiftM) +
                                  " m of one payload");
  }
  try {
    model::validate(faulty_vehicle(s.vehicle, s.faults), "the car with its payloads");
  } catch (const std::exception& e) {
    throw std::invalid_argument(file.string() + ": fault: " + e.what());
  }
}

/// Where a segment starts [m]: within kMaxRoadStartM of the origin. Farther, the distances of a profile
/// added to it round together (a CSV profile's rows would all fall on one point) and the error would
/// blame the profile instead of this key.
double segment_start(io::TomlTable& t, double start_m) {
  if (!(std::isfinite(start_m) && std::fabs(start_m) <= kMaxRoadStartM))
    t.fail("start", "must be a finite distance within +-" +
                        std::to_string(static_cast<long>(kMaxRoadStartM)) + " m of the origin, got " +
                        number_text(start_m));
  return start_m;
}

/// What a crg road needs of the scenario to place the car and check the run: the car's geometry and the
/// path distances the run covers (the rear axle at the start to the front axle and its preview at the end).
struct CrgContext {
  double wheelbase_m = 0.0;
  double front_half_track_m = 0.0;
  double rear_half_track_m = 0.0;
  double start_distance_m = 0.0;
  double first_m = 0.0;
  double last_m = 0.0;
};

/// [[road]] type = "crg": the file read once here, the car placed on it and the run checked against it.
road::CrgSegment parse_crg_segment(io::TomlTable& t, const std::filesystem::path& base,
                                   const CrgContext& car) {
  road::CrgSegment c;
  const std::filesystem::path file = t.string("file");
  c.path = (file.is_relative() ? base / file : file).string();
  c.lateral_offset_m = t.number_or("lateral_offset", 0.0);
  const bool has_start = t.has("start");
  const double start = has_start ? t.number("start") : 0.0;
  const std::string past_end = t.string_or("past_end", "error");
  try {
    c.past_end = road::crg_past_end_from_string(past_end);
  } catch (const std::exception& e) {
    t.fail("past_end", e.what());
  }
  c.path_start_m = car.start_distance_m;
  try {
    c.surface = std::make_shared<const road::CrgSurface>(road::read_crg_file(c.path));
  } catch (const std::exception& e) {
    t.fail("file", e.what());
  }
  // By default the rear axle starts on the road's first cross section.
  c.start_u_m = has_start ? start : std::min(c.surface->u_start() + car.wheelbase_m, c.surface->u_end());
  try {
    const road::CrgRoad road(c.surface,
                             road::CrgPlacement{c.start_u_m, c.path_start_m, c.lateral_offset_m, c.past_end});
    for (const double lateral :
         {car.front_half_track_m, -car.front_half_track_m, car.rear_half_track_m, -car.rear_half_track_m})
      road.check_lateral(lateral);
    road.check_travel(car.first_m, car.last_m);
  } catch (const std::exception& e) {
    // CrgRoad names the key its message concerns; a wheel beyond the border is the lateral offset's.
    std::string message = e.what(), key = "lateral_offset";
    for (const std::string k : {"start", "past_end", "lateral_offset"})
      if (message.starts_with(k + ": ")) key = k, message = message.substr(k.size() + 2);
    t.fail(key, message);
  }
  return c;
}

road::RoadSegment parse_segment(io::TomlTable t, const std::filesystem::path& base, const CrgContext& car) {
  const std::string type = t.string("type");
  road::RoadSegment segment;
  if (type == "bump") {
    road::BumpSegment b;
    b.start_m = segment_start(t, t.number("start"));
    b.length_m = t.number("length");
    b.height_m = t.number("height");
    b.tracks = parse_tracks(t);
    segment = b;
  } else if (type == "iso") {
    road::IsoSegment s;
    const std::string road_class = t.string("class");
    try {
      s.road_class = road::road_class_from_string(road_class);
    } catch (const std::exception&) {
      t.fail("class", "must be an ISO 8608 class A to H, got \"" + road_class + "\"");
    }
    s.start_m = segment_start(t, t.number_or("start", s.start_m));
    s.length_m = t.number("length");
    const std::int64_t seed = t.integer_or("seed", 1);
    if (seed < 0) t.fail("seed", "must be >= 0");
    s.seed = static_cast<std::uint64_t>(seed);
    s.spacing_m = t.number_or("spacing", s.spacing_m);
    s.min_frequency = t.number_or("min_frequency", s.min_frequency);
    s.max_frequency = t.number_or("max_frequency", s.max_frequency);
    s.fade_in_m = t.number_or("fade_in", s.fade_in_m);
    s.fade_out_m = t.number_or("fade_out", s.fade_out_m);
    segment = s;
  } else if (type == "csv") {
    road::CsvSegment c;
    const std::filesystem::path file = t.string("file");
    c.path = (file.is_relative() ? base / file : file).string();
    c.start_m = segment_start(t, t.number_or("start", 0.0));
    segment = c;
  } else if (type == "crg") {
    segment = parse_crg_segment(t, base, car);
  } else {
    t.fail("type", "must be \"bump\", \"iso\", \"csv\" or \"crg\", got \"" + type + "\"");
  }
  t.finish();
  try {
    road::validate(segment);
  } catch (const std::exception& e) {
    t.fail(segment_key(e.what()), e.what());
  }
  return segment;
}

double positive(io::TomlTable& t, std::string_view key, double value) {
  if (!(value > 0.0)) t.fail(key, "must be > 0, got " + std::to_string(value));
  return value;
}

/// A scenario's name names its output folder: letters, digits, '-', '_' and '.', not starting with '.'
/// (so never "..", a path separator or a hidden folder).
void check_name(io::TomlTable& t, const std::string& name) {
  const bool safe = !name.empty() && name.size() <= 100 && name.front() != '.' &&
                    std::all_of(name.begin(), name.end(), [](char c) {
                      return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.';
                    });
  if (!safe)
    t.fail("name",
           "must be 1 to 100 letters, digits, '-', '_' or '.' not starting with '.' (it names the output "
           "folder), got \"" +
               name + "\"");
}

/// [scenario]: the name, the vehicle (its file read now), the speed, the duration and the start.
void read_head(io::TomlTable& root, const std::filesystem::path& base, Scenario& s) {
  io::TomlTable head = root.table("scenario");
  s.name = head.string("name");
  check_name(head, s.name);
  s.description = head.string_or("description", "");
  const std::filesystem::path vehicle = head.string("vehicle");
  s.vehicle_file = vehicle.is_relative() ? base / vehicle : vehicle;
  s.speed_mps = positive(head, "speed_kmh", head.number("speed_kmh")) / 3.6;
  if (!(s.speed_mps <= control_setup::kMaxSpeedMps))
    head.fail("speed_kmh",
              "must be at most 400 km/h (a road vehicle), got " + number_text(s.speed_mps * 3.6));
  s.duration_s = positive(head, "duration", head.number("duration"));
  if (s.duration_s > kMaxDurationS)
    head.fail("duration", "must be at most " + std::to_string(static_cast<int>(kMaxDurationS)) + " s, got " +
                              std::to_string(s.duration_s));
  s.start_distance_m = head.number_or("start_distance", 0.0);
  head.finish();
  try {
    s.vehicle = io::load_vehicle(s.vehicle_file);
  } catch (const std::exception& e) {
    throw std::invalid_argument(s.file.string() + ": scenario.vehicle: " + e.what());
  }
}

/// The controller side ([control], [sensors], [observer], [controllers.*]: what an ECU is configured
/// with), with the simulator's own keys of [sensors] (bias and seed).
void read_controller_side(io::TomlTable& root, Scenario& s) {
  control_setup::ControlSetupReading reading;
  for (const realtime_catalogue::ControllerInfo& c : catalogue::controller_catalogue())
    reading.laws.push_back(c.name);
  reading.other_sensor_keys = [&s](io::TomlTable& sensors) {
    plant::SensorSettings& n = s.sensors;
    n.acceleration_bias = sensors.number_or("acceleration_bias", n.acceleration_bias);
    n.position_bias = sensors.number_or("position_bias", n.position_bias);
    const std::int64_t seed = sensors.integer_or("seed", 1);
    if (seed < 0) sensors.fail("seed", "must be >= 0");
    n.seed = static_cast<std::uint64_t>(seed);
  };
  const control_setup::ControlSetup control = control_setup::read_control_setup(root, s.document, reading);
  s.ts = control.ts;
  s.sensors.set = control.measurements;
  s.sensors.acceleration_noise = control.acceleration_noise;
  s.sensors.position_noise = control.position_noise;
  s.estimation = control.estimation;
  s.observer = control.observer;
  s.observer_gain = control.observer_gain;
  s.observer_design = control.observer_design;
  s.kalman = control.kalman;
  s.kalman_plant_force_law = control.kalman_plant_force_law;
  if (control.er_damper)
    throw std::invalid_argument(s.file.string() +
                                ": control.er_damper: a scenario's dampers are its plant's: [plant] damper = "
                                "\"er\" and [plant.er_damper]");
  control_setup::check_valve_against_period(s.control_setup(), s.vehicle);
}

/// [plant]: the integration step, the contact and stops, the damper and its ER coefficients, the log rate.
void read_plant(io::TomlTable& plant, Scenario& s) {
  s.plant.step = positive(plant, "step", plant.number_or("step", s.plant.step));
  s.plant.tyre_contact = plant.boolean_or("tyre_contact", s.plant.tyre_contact);
  s.plant.bump_stops = plant.boolean_or("bump_stops", s.plant.bump_stops);
  const std::string damper = plant.string_or("damper", "ideal");
  if (damper == "ideal") {
    s.damper = DamperKind::ideal;
  } else if (damper == "er") {
    s.damper = DamperKind::er;
  } else {
    plant.fail("damper", "must be \"ideal\" or \"er\", got \"" + damper + "\"");
  }
  const std::string log_rate = plant.string_or("log", "control");
  if (log_rate == "control") {
    s.log_rate = LogRate::control;
  } else if (log_rate == "plant") {
    s.log_rate = LogRate::plant;
  } else {
    plant.fail("log",
               "must be \"control\" (a row per control period) or \"plant\" (a row per plant step), got \"" +
                   log_rate + "\"");
  }
  if (auto er = plant.optional_table("er_damper"))
    s.er_damper = control_setup::read_er_damper_law(*er, s.er_damper);
  plant.finish();
}

/// The period must be a whole number of plant steps, and the run a bounded number of both.
void check_steps(const Scenario& s) {
  const std::string file = s.file.string();
  const double ratio = s.ts / s.plant.step;
  if (std::fabs(ratio - std::round(ratio)) > 1e-9 * ratio || ratio < 1.0) {
    throw std::invalid_argument(file + ": control.ts: must be a whole multiple of plant.step");
  }
  if (s.steps() < 1 || s.steps() > kMaxControlSteps) {
    throw std::invalid_argument(file + ": scenario.duration: gives " + std::to_string(s.steps()) +
                                " control steps of control.ts = " + std::to_string(s.ts) +
                                " s, must give 1 to " + std::to_string(kMaxControlSteps));
  }
  const double plant_steps = static_cast<double>(s.steps()) * std::round(ratio);
  if (plant_steps > static_cast<double>(kMaxPlantSteps)) {
    throw std::invalid_argument(
        file + ": plant.step: " + number_text(s.plant.step) + " s gives " + number_text(plant_steps) +
        " plant steps over scenario.duration = " + number_text(s.duration_s) + " s, at most " +
        std::to_string(kMaxPlantSteps) + " (a longer step, or a shorter run)");
  }
}

/// [preview]: the look-ahead road sensor (its seed defaults to the sensors').
void read_preview(io::TomlTable& preview, Scenario& s) {
  RoadPreviewSettings& p = s.preview;
  p.distance_m = preview.number_or("distance", 0.0);
  p.noise_m = preview.number_or("noise", p.noise_m);
  p.delay_s = preview.number_or("delay", p.delay_s);
  p.spacing_m = preview.number_or("spacing", p.spacing_m);
  if (preview.has("resampling")) {
    const std::string r = preview.string_or("resampling", "mean");
    if (r == "mean") {
      p.resampling = PreviewResampling::mean;
    } else if (r == "point") {
      p.resampling = PreviewResampling::point;
    } else {
      preview.fail("resampling",
                   "must be \"mean\" (a column is the profile's mean over the period's travel) or \"point\" "
                   "(the profile at the column's point), got \"" +
                       r + "\"");
    }
  }
  const std::int64_t seed = preview.integer_or("seed", static_cast<std::int64_t>(s.sensors.seed));
  if (seed < 0) preview.fail("seed", "must be >= 0");
  p.seed = static_cast<std::uint64_t>(seed);
  if (!(std::isfinite(p.distance_m) && p.distance_m > 0.0))
    preview.fail("distance",
                 "must be a finite number > 0 m (how far ahead of the front axle the sensor sees)");
  if (!(std::isfinite(p.noise_m) && p.noise_m >= 0.0))
    preview.fail("noise", "must be a finite number >= 0 m");
  if (!(std::isfinite(p.delay_s) && p.delay_s >= 0.0))
    preview.fail("delay", "must be a finite number >= 0 s");
  if (!(std::isfinite(p.spacing_m) && p.spacing_m >= kMinPreviewSpacing && p.spacing_m <= 1.0))
    preview.fail("spacing", "must lie in [0.001, 1] m (a profile point every millimetre at most)");
  preview.finish();
}

}  // namespace

long Scenario::steps() const {
  return std::lround(duration_s / ts);
}

std::optional<io::TomlTable> Scenario::controller_settings(std::string_view controller) const {
  return control_setup::controller_settings(document, file, controller);
}

control_setup::ControlSetup Scenario::control_setup() const {
  control_setup::ControlSetup c;
  c.file = file;
  c.vehicle_file = vehicle_file;
  c.ts = ts;
  c.measurements = sensors.set;
  c.acceleration_noise = sensors.acceleration_noise;
  c.position_noise = sensors.position_noise;
  c.estimation = estimation;
  c.observer = observer;
  c.observer_gain = observer_gain;
  c.observer_design = observer_design;
  c.kalman = kalman;
  c.kalman_plant_force_law = kalman_plant_force_law;
  // The controller side knows the dampers the car has, as an ECU's settings say them.
  if (damper == DamperKind::er) c.er_damper = er_damper;
  c.document = document;
  return c;
}

Scenario load_scenario(const std::filesystem::path& file, const std::vector<ScenarioOverride>& overrides) {
  toml::table document = io::parse_toml_file(file);
  apply_overrides(document, overrides, file.string());
  return parse_scenario(std::make_shared<const toml::table>(std::move(document)), file);
}

Scenario parse_scenario(std::shared_ptr<const toml::table> document, const std::filesystem::path& file) {
  Scenario s;
  s.file = file;
  s.document = std::move(document);
  io::TomlTable root(*s.document, file.string(), "");
  const std::filesystem::path base = file.parent_path();
  read_head(root, base, s);
  read_controller_side(root, s);
  if (auto plant = root.optional_table("plant")) read_plant(*plant, s);
  check_steps(s);
  if (auto preview = root.optional_table("preview")) read_preview(*preview, s);
  if (root.has("road")) {
    const CrgContext car{s.vehicle.wheelbase(),
                         s.vehicle.tf,
                         s.vehicle.tr,
                         s.start_distance_m,
                         s.start_distance_m - s.vehicle.wheelbase(),
                         s.start_distance_m + s.speed_mps * s.duration_s + s.preview.distance_m};
    for (io::TomlTable& segment : root.tables("road")) s.road.push_back(parse_segment(segment, base, car));
  }
  if (root.has("fault")) {
    for (io::TomlTable& fault : root.tables("fault")) s.faults.push_back(parse_fault(fault, s.duration_s));
    check_payloads(s, file);
  }
  root.finish();
  return s;
}

}  // namespace semiactive::sim
