#pragma once
/// Observer gain files (JSON, data/observers/*.json), format "semiactive-observer-gain/2":
///   format, vehicle, ts, measurements, lambda, mu, radius, noise {accel, position}, method,
///   solver_status, gamma, h2_norm, pole_radius, disk_distance, poles [[re, im] x 18],
///   state_names (18), measurement_names (8), state_scale (18), L (18 rows of 8),
///   damping_design ("nominal", "robust", "scheduled"), and for robust / scheduled designs
///   filter_gains (1, or 5 affine / 16 multilinear, each 18 rows of 8), schedule ("affine",
///   "multilinear"; scheduled only), damping_box {c_min, c_max, c_nom (4)}; figures vertex_radius,
///   vertex_disk_distance, vertex_radii (16), interior_samples, sampled_radius, sampled_disk_distance,
///   design_seconds (optional).
/// Format /1 files (no damping_design, no filter gains) still load: they run as nominal gains
/// (M = A_obs^-1 L). Errors name the file, the key and the reason.
#include <filesystem>

#include <nlohmann/json.hpp>

#include "semiactive/observer/observer_gain.hpp"

namespace semiactive::observer_design {

nlohmann::json gain_to_json(const observer::ObserverGain& gain);
/// Throws std::invalid_argument "origin: key: reason" (missing key, wrong type, wrong size, not finite,
/// out of range).
observer::ObserverGain gain_from_json(const nlohmann::json& j, const std::string& origin = "gain");

/// Writes the file (creating its folder); throws std::runtime_error when it cannot.
void save_gain(const observer::ObserverGain& gain, const std::filesystem::path& file);
/// Throws std::runtime_error "file: file not found" / a JSON syntax error, or gain_from_json's errors.
observer::ObserverGain load_gain(const std::filesystem::path& file);

}  // namespace semiactive::observer_design
