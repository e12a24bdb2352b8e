#include "semiactive/control_setup/control_setup.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "semiactive/control_setup/physical_ranges.hpp"
#include "semiactive/observer/augmented_model.hpp"

namespace semiactive::control_setup {

namespace {

void read_control(io::TomlTable& control, const std::filesystem::path& base, Estimation default_estimation,
                  ControlSetup& s) {
  s.ts = control.number_or("ts", s.ts);
  if (!(s.ts > 0.0)) control.fail("ts", "must be > 0, got " + std::to_string(s.ts));
  if (!(s.ts >= kMinControlPeriodS && s.ts <= kMaxControlPeriodS))
    control.fail("ts", "must lie in [0.0001, 0.1] s (10 kHz to 10 Hz), got " + std::to_string(s.ts));
  const std::string set = control.string_or("measurements", "slides");
  try {
    s.measurements = model::parse_measurement_set(set);
  } catch (const std::exception& e) {
    control.fail("measurements", e.what());
  }
  const std::string estimation =
      control.string_or("estimation", default_estimation == Estimation::observer ? "observer" : "true-state");
  if (estimation == "true-state") {
    s.estimation = Estimation::true_state;
  } else if (estimation == "observer") {
    s.estimation = Estimation::observer;
  } else {
    control.fail("estimation", "must be \"true-state\" or \"observer\", got \"" + estimation + "\"");
  }
  // Default: the Kalman filter, which in the loop keeps the MPC within a point or two of its true-state
  // indices where the fixed LMI gain loses most of them (docs/observer.md); a gain file means the gain.
  const std::string observer =
      control.string_or("observer", control.has("observer_gain") ? "gain" : "kalman");
  if (observer == "gain") {
    s.observer = ObserverKind::gain;
  } else if (observer == "kalman") {
    s.observer = ObserverKind::kalman;
  } else {
    control.fail("observer", "must be \"gain\" or \"kalman\", got \"" + observer + "\"");
  }
  if (control.has("observer_gain")) {
    if (s.observer == ObserverKind::kalman)
      control.fail("observer_gain",
                   "is a gain file, not used by observer = \"kalman\" (its gain is computed online)");
    const std::filesystem::path gain = control.string("observer_gain");
    s.observer_gain = gain.is_relative() ? base / gain : gain;
  }
  for (const char* key :
       {"kalman_road_noise", "kalman_state_noise", "kalman_force_noise", "kalman_force_law"}) {
    if (control.has(key) && s.observer != ObserverKind::kalman)
      control.fail(key,
                   "is a setting of observer = \"kalman\", the scenario has observer = \"" + observer + "\"");
  }
  observer::KalmanSettings& k = s.kalman;
  k.road_noise = control.number_or("kalman_road_noise", k.road_noise);
  if (!(std::isfinite(k.road_noise) && k.road_noise > 0.0))
    control.fail("kalman_road_noise", "must be > 0 (m per step), got " + std::to_string(k.road_noise));
  k.state_noise = control.number_or("kalman_state_noise", k.state_noise);
  if (!(std::isfinite(k.state_noise) && k.state_noise >= 0.0))
    control.fail("kalman_state_noise", "must be >= 0, got " + std::to_string(k.state_noise));
  k.force_noise = control.number_or("kalman_force_noise", k.force_noise);
  if (!(std::isfinite(k.force_noise) && k.force_noise >= 0.0))
    control.fail("kalman_force_noise", "must be >= 0 (N), got " + std::to_string(k.force_noise));
  const std::string law = control.string_or("kalman_force_law", "plant");
  if (law != "plant" && law != "linear")
    control.fail("kalman_force_law",
                 "must be \"plant\" (the force law of the car's dampers, the ER damper's where it has it) or "
                 "\"linear\" (F = c z_def_dot), got \"" +
                     law + "\"");
  s.kalman_plant_force_law = law == "plant";
  if (auto er = control.optional_table("er_damper")) s.er_damper = read_er_damper_law(*er);
  control.finish();
}

void read_design(io::TomlTable& design, observer::DesignSettings& d) {
  d.lambda = design.number_or("lambda", d.lambda);
  d.mu = design.number_or("mu", d.mu);
  d.radius = design.number_or("radius", d.radius);
  const std::string method = design.string_or("method", std::string(observer::to_string(d.method)));
  try {
    d.method = observer::parse_design_method(method);
  } catch (const std::exception& e) {
    design.fail("method", e.what());
  }
  try {
    d.validate();
  } catch (const std::exception& e) {
    // The message names the setting it is about; the disk's condition is about mu and radius.
    const std::string why = e.what();
    design.fail(why.find("lambda must") != std::string::npos ? "lambda"
                : why.find("mu must") != std::string::npos   ? "mu"
                                                             : "radius",
                why);
  }
  design.finish();
}

/// Every [controllers.<name>] table must name a known law.
void check_controller_tables(io::TomlTable controllers, const std::vector<std::string>& laws) {
  std::string known;
  for (const std::string& name : laws) known += (known.empty() ? "" : ", ") + name;
  for (const std::string& key : controllers.keys()) {
    if (std::find(laws.begin(), laws.end(), key) == laws.end())
      controllers.fail(key, "no controller of this name (known: " + known + ")");
    controllers.table(key);
  }
}

}  // namespace

model::ErDamperLaw read_er_damper_law(io::TomlTable& t, const model::ErDamperLaw& defaults) {
  enum class Bound { any, non_negative, positive };
  const auto read = [&t](const char* key, double fallback, Bound bound) {
    const double v = t.number_or(key, fallback);
    const bool inside = bound == Bound::any || (bound == Bound::positive ? v > 0.0 : v >= 0.0);
    if (!(std::isfinite(v) && inside)) {
      const char* range = bound == Bound::any ? "" : bound == Bound::positive ? " > 0" : " >= 0";
      t.fail(key, std::string("must be a finite number") + range + ", got " + std::to_string(v));
    }
    return v;
  };
  model::ErDamperLaw e = defaults;
  e.c0 = read("c0", e.c0, Bound::non_negative);
  e.k0 = read("k0", e.k0, Bound::non_negative);
  e.fc = read("fc", e.fc, Bound::positive);  // the damping-to-duty-cycle map divides by it
  e.c1 = read("c1", e.c1, Bound::positive);
  e.k1 = read("k1", e.k1, Bound::non_negative);  // as the plant's damper (damper/er_damper.hpp)
  e.reference_rate = read("reference_rate", e.reference_rate, Bound::positive);
  t.finish();
  return e;
}

std::optional<io::TomlTable> controller_settings(const std::shared_ptr<const toml::table>& document,
                                                 const std::filesystem::path& file,
                                                 std::string_view controller) {
  if (!document) return std::nullopt;
  // A view of the whole document for this one lookup: a `controllers` or `controllers.<name>` that is not
  // a table is an error naming it, not a law left at its defaults.
  io::TomlTable root(*document, file.string(), "");
  std::optional<io::TomlTable> controllers = root.optional_table("controllers");
  if (!controllers) return std::nullopt;
  return controllers->optional_table(controller);
}

std::optional<io::TomlTable> ControlSetup::controller_settings(std::string_view controller) const {
  return control_setup::controller_settings(document, file, controller);
}

ControlSetup read_control_setup(io::TomlTable& root, std::shared_ptr<const toml::table> document,
                                const ControlSetupReading& reading) {
  ControlSetup s;
  s.file = root.file();
  s.document = std::move(document);
  s.estimation = reading.estimation;
  if (auto control = root.optional_table("control"))
    read_control(*control, s.file.parent_path(), reading.estimation, s);
  s.observer_design.lambda = observer::default_lambda(s.measurements);
  if (auto design = root.optional_table("observer")) read_design(*design, s.observer_design);
  if (auto sensors = root.optional_table("sensors")) {
    s.acceleration_noise = sensors->number_or("acceleration_noise", s.acceleration_noise);
    s.position_noise = sensors->number_or("position_noise", s.position_noise);
    if (reading.other_sensor_keys) reading.other_sensor_keys(*sensors);
    if (s.acceleration_noise < 0.0) sensors->fail("acceleration_noise", "must be >= 0");
    if (s.position_noise < 0.0) sensors->fail("position_noise", "must be >= 0");
    sensors->finish();
  }
  // The laws read their own tables when they are built (make_controller finishes them).
  if (root.has("controllers")) check_controller_tables(root.table("controllers"), reading.laws);
  return s;
}

}  // namespace semiactive::control_setup
