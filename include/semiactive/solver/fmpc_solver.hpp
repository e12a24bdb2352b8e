#pragma once
/// FMPC: a structure-exploiting interior-point solver for OcpQp (Wang & Boyd, "Fast model predictive
/// control using online optimization", 2010), with a primal-dual accurate mode.
///
///   QpDimensions dims{.N = 10, .nx = 14, .nu = 4};
///   OcpQp qp(dims);                       // fill once; later overwrite in place (see ocp_qp.hpp)
///   FmpcSolver solver(dims, FmpcSettings::real_time());
///   FmpcInfo info = solver.solve(qp);     // cold start
///   OcpQpSolution warm = solver.solution();   // copy once at set-up (allocates)
///   // each period:  qp.x0 = ...; qp.B[k] = ...;  warm = solver.solution(); warm.shift();
///   MatrixChanges changed = MatrixChanges::none();
///   changed.B = true;                     // the caller says which matrices it rewrote
///   info = solver.solve(qp, warm, changed);   // warm start: last solution shifted by one stage
///
/// Method. Inequalities (box bounds on u_k and x_k, general rows lg <= C x + D u <= ug through a slack t = C
/// x + D u of their own, HPIPM's way) are handled by a log barrier. The Newton step of
/// the equality-constrained barrier problem (infeasible start: the dynamics need not hold at the
/// start) is an LQ problem solved by a Riccati recursion, O(N (nx + nu)^3) per step; when nu is small
/// against nx and the odd states are unbounded, the stages are first paired (partial condensing, the
/// recursion then runs on N/2 stages of 2 nu inputs: about a third fewer flops, still linear in N), and
/// stages with equal matrices share one copy of them. General rows add C'Sigma C (and the D terms) to the
/// stage Hessians of the recursion, so a problem with general rows always takes the stage-wise recursion
/// (the pairs' Hessians would change at every step). Real-time mode
/// keeps kappa fixed and takes at most K steps (bounded, deterministic work); accurate mode drives
/// the barrier to zero by Mehrotra predictor-corrector steps (one factorisation, two solves each).
/// Iterates always stay strictly inside the bounds; the dynamics hold at convergence.
///
/// Scaling. The data are equilibrated (Ruiz: rows and columns of the KKT matrix brought to norms of order
/// one, one scale per state, per input and for the objective, recomputed when a matrix changes), so kappa and
/// the scaled tolerances are in units of order one whatever the caller's units; results are returned
/// unscaled, and solved is only reported when the KKT conditions hold in the caller's units.
///
/// Real-time discipline. All memory is allocated by the constructor; solve() does not allocate,
/// does not throw, and never returns NaN or Inf: bad data are reported by a status before any work
/// (the solution then keeps its previous content), and on failure the best iterate is returned.
#include <memory>

#include "semiactive/solver/fmpc_info.hpp"
#include "semiactive/solver/fmpc_settings.hpp"
#include "semiactive/solver/matrix_changes.hpp"
#include "semiactive/solver/ocp_qp.hpp"
#include "semiactive/solver/ocp_qp_solution.hpp"
#include "semiactive/solver/qp_dimensions.hpp"

namespace semiactive::solver {

namespace detail {
struct FmpcWorkspace;
}

class FmpcSolver {
 public:
  /// Allocates everything for dims. Throws std::invalid_argument if dims or settings are invalid.
  explicit FmpcSolver(const QpDimensions& dims, const FmpcSettings& settings = {});
  ~FmpcSolver();
  FmpcSolver(FmpcSolver&&) noexcept;
  FmpcSolver& operator=(FmpcSolver&&) noexcept;
  FmpcSolver(const FmpcSolver&) = delete;
  FmpcSolver& operator=(const FmpcSolver&) = delete;

  /// Solve from a cold start (inputs at the middle of their bounds or 0, states simulated). `changed`: the
  /// matrices the caller rewrote since the previous solve (ignored on the first solve, which takes all).
  FmpcInfo solve(const OcpQp& problem, const MatrixChanges& changed = MatrixChanges::all()) noexcept;
  /// Solve from a warm start (primal, and duals if warm_start.has_duals), projected strictly
  /// inside the bounds. warm_start may alias solution().
  FmpcInfo solve(const OcpQp& problem, const OcpQpSolution& warm_start,
                 const MatrixChanges& changed = MatrixChanges::all()) noexcept;

  /// Only the checks solve() makes before any work (status solved if the data are fine). No allocation.
  FmpcInfo check(const OcpQp& problem) noexcept;

  /// The last returned iterate (caller's units), with duals; valid when has_solution(status).
  const OcpQpSolution& solution() const noexcept;
  const QpDimensions& dimensions() const noexcept;
  const FmpcSettings& settings() const noexcept;
  /// Change settings between solves (no allocation). Throws std::invalid_argument if invalid.
  void set_settings(const FmpcSettings& settings);

 private:
  FmpcInfo solve_impl(const OcpQp& problem, const OcpQpSolution* warm_start,
                      const MatrixChanges& changed) noexcept;
  std::unique_ptr<detail::FmpcWorkspace> w_;
};

/// Checks the problem before any work: sizes, finiteness, lb < ub (lg < ug), R_k > 0, and (optionally)
/// PSD stage Hessians. Throws std::invalid_argument naming the status, the fault and the stage (as
/// validate() does in model, control and road: a set-up check). Allocates a solver for the problem's
/// sizes; in real time, FmpcSolver::check returns the same verdict as a status instead.
void validate(const OcpQp& problem, bool check_convexity = true);

}  // namespace semiactive::solver
