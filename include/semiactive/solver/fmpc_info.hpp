#pragma once
/// What a solve reports, every time.
#include <string_view>

#include <Eigen/Core>

#include "semiactive/solver/solver_status.hpp"

namespace semiactive::solver {

struct FmpcInfo {
  SolverStatus status = SolverStatus::InvalidData;
  int iterations = 0;            ///< Newton (real time) or interior-point (accurate) iterations
  int factorizations = 0;        ///< Riccati factorisations (one per iteration)
  double objective = 0.0;        ///< objective at the returned iterate, caller's units
  double primal_residual = 0.0;  ///< max dynamics defect, caller's units of the states
  double dual_residual = 0.0;    ///< ||stationarity of the (barrier) Lagrangian||_inf, scaled
  double duality_gap = 0.0;      ///< bound on f - f*: m*kappa (real time) or m*mu (accurate), caller's units
  double max_bound_violation = 0.0;    ///< of the returned iterate (0: strictly inside), caller's units
  bool best_iterate_returned = false;  ///< true when a failure made the solver return its best iterate
  double solve_time_us = 0.0;          ///< wall time of solve(), microseconds
  std::string_view detail;             ///< static text naming the faulty data when status is an error
  Eigen::Index stage = -1;             ///< stage of the faulty data, -1 if not stage data
};

}  // namespace semiactive::solver
