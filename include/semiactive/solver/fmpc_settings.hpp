#pragma once
/// Settings of the FMPC solver. All quantities marked "scaled" refer to the internally scaled
/// problem (Ruiz equilibration: the columns and rows of its KKT matrix have norms of order one), so that
/// the defaults fit any problem whatever its units.
#include "semiactive/solver/solve_mode.hpp"

namespace semiactive::solver {

struct FmpcSettings {
  /// real_time: Wang & Boyd, fixed barrier weight kappa, at most max_newton_steps Newton steps; accurate:
  /// primal-dual (Mehrotra) interior point to tolerance, the same Riccati Newton step.
  SolveMode mode = SolveMode::real_time;

  // Real-time mode (primal barrier, infeasible-start Newton).
  double kappa = 1e-2;               ///< barrier weight (scaled objective units); > 0
  int max_newton_steps = 5;          ///< K: Newton steps per solve; >= 1
  double realtime_tolerance = 1e-8;  ///< stop early when ||barrier KKT residual||_2 (scaled) < this
  double line_search_alpha = 0.01;   ///< sufficient-decrease fraction of the residual norm
  double line_search_beta = 0.5;     ///< backtracking factor
  int max_line_search_steps = 30;    ///< backtracking steps per Newton step

  // Accurate mode (primal-dual interior point).
  /// Relative tolerance of the KKT conditions in the caller's units (see SolverStatus::solved and the
  /// FmpcInfo::relative_* fields); the iterations first stop on the scaled residuals at this tolerance and
  /// go on, tightening them, until the caller's conditions hold. Both modes report solved only then.
  double tolerance = 1e-8;
  int max_iterations = 100;             ///< interior-point iterations; >= 1
  double fraction_to_boundary = 0.995;  ///< step kept at least this fraction inside the bounds; the fraction
                                        ///< used is max(this, 1 - mu) (mu: scaled mean complementarity), so
                                        ///< steps near the solution go closer to the boundary
  /// Warm starts with duals: the bound multipliers are raised so that every product slack * multiplier is at
  /// least this fraction of their mean (centring; the large multipliers of the active bounds are kept); 0:
  /// off.
  double warm_dual_floor = 0.1;

  // Both modes.
  double interior_margin = 1e-3;  ///< a (warm) start is pushed this far (scaled) inside the bounds
  bool check_convexity = true;    ///< verify each stage Hessian is PSD before solving (smallest
                                  ///< eigenvalue of Q - S'R^-1 S, relative tolerance 1e-9: rank-deficient
                                  ///< PSD Hessians pass); R_k > 0 is always checked
  bool scale = true;              ///< scale inputs, states and objective internally
  /// Newton step by partial condensing: stages paired, the state inside each pair eliminated, the Riccati
  /// recursion on ceil(N/2) stages of 2 nu inputs. Used when it saves flops for (nx, nu) (nu small against
  /// nx), the eliminated states x_1, x_3, ... have no finite bounds and no stage has general rows (their
  /// C'Sigma C changes the pairs' Hessians at every step); otherwise the stage-wise recursion.
  /// The same Newton step either way, to rounding.
  bool partial_condensing = true;

  /// Presets (HPIPM style).
  static FmpcSettings real_time(double kappa = 1e-2, int newton_steps = 5) noexcept {
    FmpcSettings s;
    s.mode = SolveMode::real_time;
    s.kappa = kappa;
    s.max_newton_steps = newton_steps;
    return s;
  }
  static FmpcSettings accurate(double tolerance = 1e-8) noexcept {
    FmpcSettings s;
    s.mode = SolveMode::accurate;
    s.tolerance = tolerance;
    // A warm start pushed well inside the bounds is better centred and needs fewer Mehrotra iterations
    // (the margins compared: BENCHMARKS.md, "Accurate mode, fewer iterations"). Set interior_margin small
    // again to restart from an exact solution, which is already centred.
    s.interior_margin = 0.25;
    return s;
  }
};

}  // namespace semiactive::solver
