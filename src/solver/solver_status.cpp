#include "semiactive/solver/solver_status.hpp"

namespace semiactive::solver {

std::string_view to_string(SolverStatus status) noexcept {
  switch (status) {
    case SolverStatus::solved:
      return "solved";
    case SolverStatus::approximate:
      return "approximate";
    case SolverStatus::iteration_limit:
      return "iteration_limit";
    case SolverStatus::numerical_failure:
      return "numerical_failure";
    case SolverStatus::primal_infeasible:
      return "primal_infeasible";
    case SolverStatus::invalid_dimensions:
      return "invalid_dimensions";
    case SolverStatus::invalid_data:
      return "invalid_data";
    case SolverStatus::non_convex:
      return "non_convex";
    case SolverStatus::empty_bound_interval:
      return "empty_bound_interval";
  }
  return "unknown";
}

}  // namespace semiactive::solver
