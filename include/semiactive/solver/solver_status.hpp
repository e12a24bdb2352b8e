#pragma once
/// Outcome of a solve.
#include <string_view>

namespace semiactive::solver {

enum class SolverStatus {
  Solved,              ///< tolerances met (accurate mode) or barrier residual below tolerance (real time)
  IterationLimit,      ///< iteration budget used up (normal in real-time mode); best iterate returned
  NumericalFailure,    ///< factorisation failed or a step was not finite; best iterate returned
  InvalidDimensions,   ///< problem or warm start sizes differ from the solver's; nothing done
  InvalidData,         ///< NaN or Inf in the data or the warm start; nothing done
  NonConvex,           ///< R_k not positive definite or a stage Hessian not PSD; nothing done
  EmptyBoundInterval,  ///< some lb >= ub (the barrier needs an interior); nothing done
};

/// "solved", "iteration_limit", ... (snake case, as in the JSON output).
std::string_view to_string(SolverStatus status) noexcept;

/// True for Solved and IterationLimit: the returned iterate is usable (strictly inside the bounds).
constexpr bool has_solution(SolverStatus status) noexcept {
  return status == SolverStatus::Solved || status == SolverStatus::IterationLimit ||
         status == SolverStatus::NumericalFailure;
}

}  // namespace semiactive::solver
