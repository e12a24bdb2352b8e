#pragma once
// An independent solve of the limit's problem for the tests: IPOPT on the commands alone (single shooting:
// J(u) by simulating the plant, dJ/du by limit::objective_gradient, L-BFGS Hessian), with the command bounds.
#include <vector>

#include "semiactive/limit/limit_objective.hpp"

namespace semiactive::limit::testing {

struct IpoptLimit {
  std::vector<model::CornerVector> commands;
  double cost = 0.0;
  bool solved = false;  ///< IPOPT reported Solve_Succeeded
  int status = -1;      ///< Ipopt::SolverReturn
};

IpoptLimit solve_limit_with_ipopt(const LimitPlant& plant, const LimitObjective& objective,
                                  const std::vector<model::CornerVector>& start);

}  // namespace semiactive::limit::testing
