#pragma once
/// Independent reference for the solver tests: the OCP QP solved by IPOPT as a general NLP
/// (sparse, MUMPS), tolerances 1e-12, no bound relaxation.
#include "semiactive/solver/ocp_qp.hpp"
#include "semiactive/solver/ocp_qp_solution.hpp"

namespace semiactive::solver::testing {

struct IpoptResult {
  bool success = false;
  bool infeasible = false;  ///< IPOPT converged to a point of locally minimal infeasibility
  double objective = 0.0;
  OcpQpSolution solution;
  explicit IpoptResult(const QpDimensions& d) : solution(d) {}
};

IpoptResult solve_with_ipopt(const OcpQp& qp);

}  // namespace semiactive::solver::testing
