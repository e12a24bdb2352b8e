#pragma once
/// Outcome of a solve.
#include <string_view>

namespace semiactive::solver {

enum class SolverStatus {
  /// The KKT conditions of the problem hold in the caller's units, relative to the data's size: dynamics
  /// defects, stationarity and the duality gap (sum of multiplier x slack) all within the tolerance
  /// (FmpcInfo::relative_*). The only status that certifies an optimum.
  solved,
  /// Real-time mode: its Newton steps are done (or its barrier residual is below its tolerance) but the
  /// iterate does not meet the criteria of solved: an interior point within about duality_gap of the optimum
  /// (the barrier gap m kappa), dynamics defects as reported. Usable as a command, not an optimum.
  approximate,
  iteration_limit,    ///< accurate mode: iteration budget used up before solved; best iterate returned
  numerical_failure,  ///< factorisation failed, a step was not finite, or progress stalled; best iterate
                      ///< returned
  /// Accurate mode: no iterate satisfies the dynamics and the bounds, and the multipliers grew into a
  /// certificate of it (y >= 0 with C'y ~ 0 and a positive dual objective); best iterate returned.
  primal_infeasible,
  invalid_dimensions,    ///< problem or warm start sizes differ from the solver's; nothing done
  invalid_data,          ///< NaN or Inf in the data or the warm start; nothing done
  non_convex,            ///< R_k not positive definite or a stage Hessian not PSD; nothing done
  empty_bound_interval,  ///< some lb >= ub (the barrier needs an interior); nothing done
};

/// "solved", "iteration_limit", ... (snake case, as in the JSON output).
std::string_view to_string(SolverStatus status) noexcept;

/// True when the solver returned an iterate (strictly inside the bounds, finite): every status after the
/// data checks. Only solved certifies an optimum; approximate is the real-time mode's normal end.
constexpr bool has_solution(SolverStatus status) noexcept {
  return status == SolverStatus::solved || status == SolverStatus::approximate ||
         status == SolverStatus::iteration_limit || status == SolverStatus::numerical_failure ||
         status == SolverStatus::primal_infeasible;
}

/// True when the returned iterate may be applied as a control move: the solve ended normally (solved, or
/// approximate, the real-time mode's end) or used up its iteration budget on the way (iteration_limit).
/// A numerical_failure or primal_infeasible iterate is returned for diagnosis (has_solution) only.
constexpr bool usable_as_command(SolverStatus status) noexcept {
  return status == SolverStatus::solved || status == SolverStatus::approximate ||
         status == SolverStatus::iteration_limit;
}

}  // namespace semiactive::solver
