#pragma once
/// The exchange format "ocp-qp/1" (JSON) of solver::OcpQp, for replay and for cross-checking solvers. A
/// library of its own above the solver, so that the real-time core has no JSON (nor file I/O) in its headers:
///
///   { "format": "ocp-qp/1", "N": 10, "nx": 14, "nu": 4, "x0": [nx],
///     "stages": [ N objects: "A" (nx x nx, list of rows), "B" (nx x nu), "b" (nx),
///                 "Q" (nx x nx), "S" (nu x nx), "R" (nu x nu), "q" (nx), "r" (nu),
///                 "lbu", "ubu" (nu), "lbx", "ubx" (nx),
///                 general rows lg <= C x + D u <= ug: "C" (m x nx), "D" (m x nu), "lg", "ug" (m) ],
///     "terminal": { "Q" (nx x nx), "q" (nx), "lbx", "ubx" (nx), "C" (m x nx), "lg", "ug" (m) } }
///
/// A missing bound list, or a null entry in one, means unbounded; a missing matrix or vector is zero;
/// bounds on x_0 (stages[0].lbx/ubx) are ignored. Written files use null for infinite bounds. The number of
/// general rows m may differ from stage to stage (C, D, lg, ug of one stage must agree): the problem gets
/// ng = the largest m of the stages (those with fewer get unbounded zero rows) and ng_terminal = the
/// terminal m.
#include <filesystem>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "semiactive/solver/fmpc_info.hpp"
#include "semiactive/solver/ocp_qp.hpp"
#include "semiactive/solver/ocp_qp_solution.hpp"

namespace semiactive::ocp_qp_io {

inline constexpr const char* kOcpQpFormat = "ocp-qp/1";
/// Sizes a file may give, checked before anything is allocated for them.
inline constexpr Eigen::Index kMaxQpHorizon = 10'000;  ///< N
inline constexpr Eigen::Index kMaxQpSize = 2'000;      ///< nx, nu, general rows of a stage
inline constexpr double kMaxQpEntries = 5e7;           ///< numbers of the problem's data (400 MB)

/// Thrown for malformed ocp-qp/1 documents; what() names the file, the field, the stage and the fault,
/// e.g. "qp.json: stages[3].B: row 2 has 3 entries, expected nu = 4".
class OcpQpFormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Parse a document. `source` prefixes error messages (a file name, say).
solver::OcpQp ocp_qp_from_json(const nlohmann::json& document, const std::string& source = "ocp-qp");
/// Read a file (throws OcpQpFormatError also for unreadable files and invalid JSON).
solver::OcpQp read_ocp_qp(const std::filesystem::path& file);

/// Serialise (infinite bounds as null, omitted when a whole list is infinite).
nlohmann::json to_json(const solver::OcpQp& problem);
void write_ocp_qp(const solver::OcpQp& problem, const std::filesystem::path& file);

/// A solve result as JSON: status, detail, iterations, objective, u (N x nu), x ((N+1) x nx),
/// max_bound_violation, primal_residual, dual_residual, duality_gap and their relative_* forms (null when
/// the status has no solution).
nlohmann::json solution_to_json(const solver::OcpQp& problem, const solver::OcpQpSolution& solution,
                                const solver::FmpcInfo& info);

}  // namespace semiactive::ocp_qp_io
