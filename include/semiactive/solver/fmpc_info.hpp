#pragma once
/// What a solve reports, every time.
#include <string_view>

#include <Eigen/Core>

#include "semiactive/solver/solver_status.hpp"

namespace semiactive::solver {

struct FmpcInfo {
  SolverStatus status = SolverStatus::invalid_data;
  int iterations = 0;            ///< Newton (real time) or interior-point (accurate) iterations
  int factorizations = 0;        ///< Riccati factorisations (one per iteration)
  double objective = 0.0;        ///< objective at the returned iterate, caller's units
  double primal_residual = 0.0;  ///< max dynamics defect, caller's units of the states
  /// ||gradient of the Lagrangian||_inf (bound multipliers: the iterate's, or kappa / slack in real-time
  /// mode), caller's units of the objective per unit of each variable
  double dual_residual = 0.0;
  /// sum over finite bounds of multiplier x slack, caller's units of the objective: a bound on f - f* at a
  /// point satisfying the dynamics (m kappa / objective scale in real-time mode)
  double duality_gap = 0.0;
  /// What solved is judged on (each <= the tolerance): primal_residual / max(||x||_inf, ||b||_inf, the
  /// largest state scale), dual_residual / (largest of the terms of the gradient of the Lagrangian: H z, q,
  /// B'pi, A'pi, pi, lam), duality_gap / max(|objective|, |z' objective gradient|, 1 / the cost scale), all
  /// in the caller's units: the scales are the problem's own (docs/qp.md), so an optimum at zero is judged
  /// against the data, not against rounding.
  double relative_primal_residual = 0.0;
  double relative_dual_residual = 0.0;
  double relative_duality_gap = 0.0;
  double max_bound_violation = 0.0;    ///< of the returned iterate (0: strictly inside), caller's units
  bool best_iterate_returned = false;  ///< true when a failure made the solver return its best iterate
  double solve_time_us = 0.0;          ///< wall time of solve(), microseconds
  std::string_view detail;             ///< static text naming the faulty data when status is an error
  Eigen::Index stage = -1;             ///< stage of the faulty data, -1 if not stage data
};

}  // namespace semiactive::solver
