#pragma once
/// Outcome of a solve.
#include <string_view>

namespace semiactive::solver {

enum class SolverStatus {
  /// The KKT conditions of the problem hold in the caller's units, relative to the data's size: dynamics
  /// defects, stationarity and the duality gap (sum of multiplier x slack) all within the tolerance
  /// (FmpcInfo::relative_*). The only status that certifies an optimum.
  Solved,
  /// Real-time mode: its Newton steps are done (or its barrier residual is below its tolerance) but the
  /// iterate does not meet the criteria of Solved: an interior point within about duality_gap of the optimum
  /// (the barrier gap m kappa), dynamics defects as reported. Usable as a command, not an optimum.
  Approximate,
  IterationLimit,    ///< accurate mode: iteration budget used up before Solved; best iterate returned
  NumericalFailure,  ///< factorisation failed, a step was not finite, or progress stalled; best iterate
                     ///< returned
  /// Accurate mode: no iterate satisfies the dynamics and the bounds, and the multipliers grew into a
  /// certificate of it (y >= 0 with C'y ~ 0 and a positive dual objective); best iterate returned.
  PrimalInfeasible,
  InvalidDimensions,   ///< problem or warm start sizes differ from the solver's; nothing done
  InvalidData,         ///< NaN or Inf in the data or the warm start; nothing done
  NonConvex,           ///< R_k not positive definite or a stage Hessian not PSD; nothing done
  EmptyBoundInterval,  ///< some lb >= ub (the barrier needs an interior); nothing done
};

/// "solved", "iteration_limit", ... (snake case, as in the JSON output).
std::string_view to_string(SolverStatus status) noexcept;

/// True when the solver returned an iterate (strictly inside the bounds, finite): every status after the
/// data checks. Only Solved certifies an optimum; Approximate is the real-time mode's normal end.
constexpr bool has_solution(SolverStatus status) noexcept {
  return status == SolverStatus::Solved || status == SolverStatus::Approximate ||
         status == SolverStatus::IterationLimit || status == SolverStatus::NumericalFailure ||
         status == SolverStatus::PrimalInfeasible;
}

/// True when the returned iterate may be applied as a control move: the solve ended normally (Solved, or
/// Approximate, the real-time mode's end) or used up its iteration budget on the way (IterationLimit).
/// A NumericalFailure or PrimalInfeasible iterate is returned for diagnosis (has_solution) only.
constexpr bool usable_as_command(SolverStatus status) noexcept {
  return status == SolverStatus::Solved || status == SolverStatus::Approximate ||
         status == SolverStatus::IterationLimit;
}

}  // namespace semiactive::solver
