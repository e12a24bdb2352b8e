#include "semiactive/solver/solve_mode.hpp"

namespace semiactive::solver {

std::string_view to_string(SolveMode mode) noexcept {
  return mode == SolveMode::real_time ? "realtime" : "accurate";
}

}  // namespace semiactive::solver
