#pragma once
/// How a QP is solved, the one name of the concept for every solver of the project (FMPC, and the LPV MPC's
/// condensed barrier solver, control/mpc_qp_solver.hpp).
#include <string_view>

namespace semiactive::solver {

enum class SolveMode {
  /// A fixed barrier weight and a few warm-started Newton steps: bounded, known work per period (Wang &
  /// Boyd); the result is an interior point near the optimum (status approximate).
  real_time,
  /// solved to the tolerance (FMPC: Mehrotra predictor-corrector; condensed: a barrier path), the KKT
  /// conditions checked in the caller's units (status solved).
  accurate,
};

/// "realtime" or "accurate" (the JSON output and the `--mode` option of `semiactive qp solve`).
std::string_view to_string(SolveMode mode) noexcept;

}  // namespace semiactive::solver
