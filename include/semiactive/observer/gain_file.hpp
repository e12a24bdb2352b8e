#pragma once
/// Observer gain files (JSON, data/observers/*.json), format "semiactive-observer-gain/1":
///   format, vehicle, ts, measurements, lambda, mu, radius, noise {accel, position}, method,
///   solver_status, gamma, h2_norm, pole_radius, disk_distance, poles [[re, im] x 18],
///   state_names (18), measurement_names (8), state_scale (18), L (18 rows of 8).
/// Every key is required except the optional robust_damping (bool, default false), vertex_radius and
/// vertex_disk_distance (worst over the 16 damping vertices, default NaN: not checked), so files written
/// before they existed still load. Errors name the file, the key and the reason.
#include <filesystem>

#include <nlohmann/json.hpp>

#include "semiactive/observer/observer_gain.hpp"

namespace semiactive::observer {

nlohmann::json gain_to_json(const ObserverGain& gain);
/// Throws std::invalid_argument "origin: key: reason" (missing key, wrong type, wrong size, not finite,
/// out of range).
ObserverGain gain_from_json(const nlohmann::json& j, const std::string& origin = "gain");

/// Writes the file (creating its folder); throws std::runtime_error when it cannot.
void save_gain(const ObserverGain& gain, const std::filesystem::path& file);
/// Throws std::runtime_error "file: file not found" / a JSON syntax error, or gain_from_json's errors.
ObserverGain load_gain(const std::filesystem::path& file);

}  // namespace semiactive::observer
