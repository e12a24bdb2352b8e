#include "semiactive/observer_design/gain_file.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "semiactive/files/output_file.hpp"
#include "semiactive/io/json_matrix.hpp"

namespace semiactive::observer_design {

// The design works on the online observer's model, gains and settings throughout.
using namespace observer;

namespace {

constexpr const char* kFormat = "semiactive-observer-gain/2";
constexpr const char* kFormatV1 = "semiactive-observer-gain/1";  // still read: no filter gains

[[noreturn]] void fail(const std::string& origin, const std::string& key, const std::string& reason) {
  throw std::invalid_argument(origin + ": " + key + ": " + reason);
}

const nlohmann::json& field(const nlohmann::json& j, const std::string& origin, const std::string& key) {
  if (!j.is_object()) fail(origin, "(root)", "must be a JSON object");
  if (!j.contains(key)) fail(origin, key, "missing");
  return j.at(key);
}

double number(const nlohmann::json& j, const std::string& origin, const std::string& key) {
  const nlohmann::json& v = field(j, origin, key);
  if (!v.is_number()) fail(origin, key, std::string("must be a number, got ") + v.type_name());
  const double x = v.get<double>();
  if (!std::isfinite(x)) fail(origin, key, "must be finite");
  return x;
}

std::string text(const nlohmann::json& j, const std::string& origin, const std::string& key) {
  const nlohmann::json& v = field(j, origin, key);
  if (!v.is_string()) fail(origin, key, std::string("must be a string, got ") + v.type_name());
  return v.get<std::string>();
}

double number_value(const nlohmann::json& v, const std::string& origin, const std::string& key) {
  // JSON has no NaN: nlohmann writes it as null, so null is "not finite" here.
  if (v.is_null()) fail(origin, key, "not finite (null, NaN or Inf when written)");
  if (!v.is_number()) fail(origin, key, std::string("must be a number, got ") + v.type_name());
  const double x = v.get<double>();
  if (!std::isfinite(x)) fail(origin, key, "not finite");
  return x;
}

Eigen::MatrixXd matrix(const nlohmann::json& j, const std::string& origin, const std::string& key, int rows,
                       int cols) {
  const nlohmann::json& v = field(j, origin, key);
  if (!v.is_array()) fail(origin, key, "must be a list of rows");
  if (static_cast<int>(v.size()) != rows) {
    fail(origin, key, "must have " + std::to_string(rows) + " rows, got " + std::to_string(v.size()));
  }
  Eigen::MatrixXd m(rows, cols);
  for (int i = 0; i < rows; ++i) {
    const nlohmann::json& row = v[static_cast<std::size_t>(i)];
    const std::string where = key + "[" + std::to_string(i) + "]";
    if (cols == 1 && !row.is_array()) {
      m(i, 0) = number_value(row, origin, where);
      continue;
    }
    if (!row.is_array() || static_cast<int>(row.size()) != cols) {
      fail(origin, where, "must be a list of " + std::to_string(cols) + " numbers");
    }
    for (int c = 0; c < cols; ++c) {
      m(i, c) = number_value(row[static_cast<std::size_t>(c)], origin, where + "[" + std::to_string(c) + "]");
    }
  }
  return m;
}

/// A name read by `parse` (which throws std::invalid_argument for one it does not know); `allowed` says
/// which names are.
template <class Value>
Value choice(const nlohmann::json& j, const std::string& origin, const std::string& key,
             Value (*parse)(std::string_view), const char* allowed) {
  const std::string name = text(j, origin, key);
  try {
    return parse(name);
  } catch (const std::invalid_argument&) {
    fail(origin, key, allowed);
  }
}

/// `noise`: the measurement noise levels the gain was designed for.
void read_noise(const nlohmann::json& j, const std::string& origin, ObserverGain& g) {
  const nlohmann::json& noise = field(j, origin, "noise");
  if (!noise.is_object()) fail(origin, "noise", "must be a table {accel, position}");
  for (const char* key : {"accel", "position"}) {
    if (!noise.contains(key)) fail(origin, std::string("noise.") + key, "missing");
    const nlohmann::json& v = noise.at(key);
    const double x = number_value(v, origin, std::string("noise.") + key);
    if (x <= 0.0) fail(origin, std::string("noise.") + key, "must be > 0");
    (std::string(key) == "accel" ? g.noise_accel : g.noise_position) = x;
  }
}

/// The optional figures of the checks at the damping vertices and at interior samples.
void read_vertex_figures(const nlohmann::json& j, const std::string& origin, ObserverGain& g) {
  if (j.contains("vertex_radius")) g.vertex_radius = number(j, origin, "vertex_radius");
  if (j.contains("vertex_disk_distance")) g.vertex_disk_distance = number(j, origin, "vertex_disk_distance");
  if (j.contains("vertex_radii")) {
    const Eigen::MatrixXd r = matrix(j, origin, "vertex_radii", 1 << model::kCorners, 1);
    g.vertex_radii.assign(r.data(), r.data() + r.size());
  }
  if (j.contains("sampled_radius")) {
    g.sampled_radius = number(j, origin, "sampled_radius");
    g.sampled_disk_distance = number(j, origin, "sampled_disk_distance");
    const double samples = number(j, origin, "interior_samples");
    if (samples < 0 || samples != std::floor(samples))
      fail(origin, "interior_samples", "must be a count >= 0");
    g.interior_samples = static_cast<int>(samples);
  }
}

/// A robust or scheduled design's filter gains (one, or one per schedule weight), its schedule and the
/// damping box they were designed over.
void read_filter_gains(const nlohmann::json& j, const std::string& origin, ObserverGain& g) {
  if (g.damping == DampingDesign::scheduled)
    g.schedule = choice(j, origin, "schedule", parse_schedule_kind, "must be 'affine' or 'multilinear'");
  const int expected = g.damping == DampingDesign::scheduled ? schedule_size(g.schedule) : 1;
  const nlohmann::json& gains = field(j, origin, "filter_gains");
  if (!gains.is_array() || static_cast<int>(gains.size()) != expected) {
    fail(origin, "filter_gains",
         "must be a list of " + std::to_string(expected) + " gain matrices for damping_design '" +
             std::string(to_string(g.damping)) + "'" +
             (g.damping == DampingDesign::scheduled
                  ? " with schedule '" + std::string(to_string(g.schedule)) + "'"
                  : std::string()) +
             (gains.is_array() ? ", got " + std::to_string(gains.size()) : std::string()));
  }
  for (int k = 0; k < expected; ++k) {
    nlohmann::json wrapper;
    const std::string key = "filter_gains[" + std::to_string(k) + "]";
    wrapper[key] = gains[static_cast<std::size_t>(k)];
    g.filter_gains.push_back(matrix(wrapper, origin, key, kAugmentedStates, kOutputs));
  }
  const nlohmann::json& box = field(j, origin, "damping_box");
  if (!box.is_object()) fail(origin, "damping_box", "must be a table {c_min, c_max, c_nom}");
  g.box.c_min = number(box, origin + ": damping_box", "c_min");
  g.box.c_max = number(box, origin + ": damping_box", "c_max");
  if (!(g.box.c_min > 0.0 && g.box.c_max > g.box.c_min))
    fail(origin, "damping_box", "needs 0 < c_min < c_max");
  g.box.c_nom = matrix(box, origin + ": damping_box", "c_nom", model::kCorners, 1);
}

}  // namespace

nlohmann::json gain_to_json(const ObserverGain& g) {
  nlohmann::json j;
  j["format"] = kFormat;
  j["vehicle"] = g.vehicle;
  j["ts"] = g.ts;
  j["measurements"] = std::string(model::to_string(g.set));
  j["lambda"] = g.lambda;
  j["mu"] = g.mu;
  j["radius"] = g.radius;
  j["noise"] = {{"accel", g.noise_accel}, {"position", g.noise_position}};
  j["method"] = std::string(to_string(g.method));
  j["solver_status"] = g.solver_status;
  j["gamma"] = g.gamma;
  j["h2_norm"] = g.h2_norm;
  j["pole_radius"] = g.pole_radius;
  j["disk_distance"] = g.disk_distance;
  j["damping_design"] = std::string(to_string(g.damping));
  j["robust_damping"] = g.robust_damping();
  if (std::isfinite(g.vertex_radius)) j["vertex_radius"] = g.vertex_radius;
  if (std::isfinite(g.vertex_disk_distance)) j["vertex_disk_distance"] = g.vertex_disk_distance;
  if (!g.vertex_radii.empty()) j["vertex_radii"] = g.vertex_radii;
  if (std::isfinite(g.sampled_radius)) {
    j["interior_samples"] = g.interior_samples;
    j["sampled_radius"] = g.sampled_radius;
    j["sampled_disk_distance"] = g.sampled_disk_distance;
  }
  if (std::isfinite(g.design_seconds)) j["design_seconds"] = g.design_seconds;
  if (!g.filter_gains.empty()) {
    j["schedule"] = std::string(to_string(g.schedule));
    j["damping_box"] = {
        {"c_min", g.box.c_min}, {"c_max", g.box.c_max}, {"c_nom", io::matrix_to_json(g.box.c_nom)}};
    nlohmann::json gains = nlohmann::json::array();
    for (const GainMatrix& M : g.filter_gains) gains.push_back(io::matrix_to_json(M));
    j["filter_gains"] = gains;
  }
  nlohmann::json poles = nlohmann::json::array();
  for (const auto& z : g.poles) poles.push_back({z.real(), z.imag()});
  j["poles"] = poles;
  std::vector<std::string> states = model::FullCarModel::state_names();
  for (const std::string& r : model::FullCarModel::road_names()) states.push_back(r);
  j["state_names"] = states;
  std::vector<std::string> measurements;
  for (int c = 0; c < model::kCorners; ++c)
    measurements.push_back("body_acceleration_" + std::string(model::kCornerNames[c]));
  const std::string position = g.set == model::MeasurementSet::slides ? "wheel_displacement_" : "deflection_";
  for (int c = 0; c < model::kCorners; ++c)
    measurements.push_back(position + std::string(model::kCornerNames[c]));
  j["measurement_names"] = measurements;
  j["state_scale"] = io::matrix_to_json(g.state_scale);
  j["L"] = io::matrix_to_json(g.L);
  return j;
}

ObserverGain gain_from_json(const nlohmann::json& j, const std::string& origin) {
  ObserverGain g;
  const std::string format = text(j, origin, "format");
  if (format != kFormat && format != kFormatV1)
    fail(origin, "format",
         "expected '" + std::string(kFormat) + "' (or '" + kFormatV1 + "'), got '" + format + "'");
  g.vehicle = text(j, origin, "vehicle");
  g.ts = number(j, origin, "ts");
  if (g.ts <= 0.0) fail(origin, "ts", "must be > 0 [s]");
  g.set = choice(j, origin, "measurements", model::parse_measurement_set, "must be 'slides' or 'production'");
  g.lambda = number(j, origin, "lambda");
  if (g.lambda <= 0.0 || g.lambda > 1.0) fail(origin, "lambda", "must be in (0, 1]");
  g.mu = number(j, origin, "mu");
  g.radius = number(j, origin, "radius");
  if (g.radius <= 0.0) fail(origin, "radius", "must be > 0");
  read_noise(j, origin, g);
  g.method = choice(j, origin, "method", parse_design_method, "must be 'lmi' or 'riccati'");
  g.solver_status = text(j, origin, "solver_status");
  g.gamma = number(j, origin, "gamma");
  g.h2_norm = number(j, origin, "h2_norm");
  g.pole_radius = number(j, origin, "pole_radius");
  g.disk_distance = number(j, origin, "disk_distance");
  // Optional (added after format /1 shipped; an older file is a nominal design, vertices not checked).
  if (j.contains("robust_damping")) {
    if (!j.at("robust_damping").is_boolean()) fail(origin, "robust_damping", "must be true or false");
    if (j.at("robust_damping").get<bool>()) g.damping = DampingDesign::robust;
  }
  if (j.contains("damping_design"))
    g.damping = choice(j, origin, "damping_design", parse_damping_design,
                       "must be 'nominal', 'robust' or 'scheduled'");
  read_vertex_figures(j, origin, g);
  if (j.contains("design_seconds")) g.design_seconds = number(j, origin, "design_seconds");
  // Filter gains: required by a robust or scheduled design of format /2 (a /1 robust file has none and
  // runs with A_obs^-1 L like a nominal gain).
  if ((format == kFormat && g.damping != DampingDesign::nominal) || j.contains("filter_gains"))
    read_filter_gains(j, origin, g);
  const Eigen::MatrixXd poles = matrix(j, origin, "poles", kAugmentedStates, 2);
  for (int i = 0; i < kAugmentedStates; ++i) g.poles.emplace_back(poles(i, 0), poles(i, 1));
  g.state_scale = matrix(j, origin, "state_scale", kAugmentedStates, 1);
  if (!(g.state_scale.array() > 0.0).all()) fail(origin, "state_scale", "every entry must be > 0");
  g.L = matrix(j, origin, "L", kAugmentedStates, kOutputs);
  return g;
}

void save_gain(const ObserverGain& gain, const std::filesystem::path& file) {
  files::write_file_atomically(file, gain_to_json(gain).dump(2) + '\n');
}

ObserverGain load_gain(const std::filesystem::path& file) {
  if (!std::filesystem::exists(file)) throw std::runtime_error(file.string() + ": file not found");
  if (!std::filesystem::is_regular_file(file))
    throw std::runtime_error(file.string() + ": not a regular file (a directory or a device)");
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot open the file");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw std::runtime_error(file.string() + ": not valid JSON: " + e.what());
  }
  return gain_from_json(j, file.string());
}

}  // namespace semiactive::observer_design
