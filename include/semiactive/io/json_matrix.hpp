#pragma once
/// Eigen matrices as JSON lists of rows (the layout of every matrix the project exchanges).
#include <Eigen/Dense>
#include <nlohmann/json.hpp>

namespace semiactive::io {

/// [[row 0], [row 1], ...]; a column vector becomes a flat list.
nlohmann::json matrix_to_json(const Eigen::MatrixXd& m);

}  // namespace semiactive::io
