#pragma once
/// Which matrices of an OcpQp the caller changed since the previous solve (OSQP's update_data_* made a
/// flag per matrix): the solver rescales, re-checks and re-pairs only what it is told changed, and
/// compares nothing with stored copies. The vectors (x0, b, q, r, all bounds) are read at every solve.
namespace semiactive::solver {

struct MatrixChanges {
  bool A = true, B = true, Q = true, S = true, R = true;
  bool C = true, D = true;  ///< general-row matrices

  /// Every matrix may have changed (the safe default; the first solve of a solver is always taken so).
  static constexpr MatrixChanges all() noexcept { return {}; }
  /// Only vectors changed (a fixed model and weights: the initial state, references, bounds).
  static constexpr MatrixChanges none() noexcept { return {false, false, false, false, false, false, false}; }
  bool any() const noexcept { return A || B || Q || S || R || C || D; }
};

}  // namespace semiactive::solver
