#pragma once
/// Checks a command makes on all of its arguments before it runs or writes anything, and on its results
/// before it reports success.
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace semiactive::apps {

/// Throws std::invalid_argument naming `option` when a name is empty, repeated or not a controller of
/// `semiactive list` (the message lists the known ones).
void check_controller_names(const std::vector<std::string>& names, const std::string& option);

/// Throws std::invalid_argument naming `option` when the output folder exists and is not a directory.
void check_output_folder(const std::filesystem::path& folder, const std::string& option);

/// The JSON paths ("metrics.rms_heave_acceleration") of the numbers of `j` that are not finite (nlohmann
/// writes NaN and Inf as null, so nulls count too). Empty when every number is finite.
std::vector<std::string> non_finite_fields(const nlohmann::json& j, const std::string& path = "");

/// Throws std::runtime_error "what: results are not finite: fields" when non_finite_fields(j) is not empty,
/// so that a run whose results hold NaN does not exit 0.
void require_finite_results(const nlohmann::json& j, const std::string& what);

}  // namespace semiactive::apps
