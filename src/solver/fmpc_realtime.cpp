// Real-time mode of the FMPC solver: infeasible-start Newton on the barrier problem with fixed kappa (Wang &
// Boyd), at most max_newton_steps steps, each with the predicted-residual line search (fmpc_line_search.cpp).
#include "fmpc_workspace.hpp"

namespace semiactive::solver::detail {

FmpcInfo FmpcWorkspace::solve_realtime() {
  FmpcInfo info;
  const double kappa = settings.kappa;
  evaluate(cur, kappa);
  bool cur_exact = true;
  // The best iterate (smallest residual) is kept in `best` only when it is not the current one: an accepted
  // step decreases the residual, so the copy is needed only before a step the line search did not accept.
  bool best_is_cur = true;
  info.status = SolverStatus::approximate;
  int it = 0;
  for (; it < settings.max_newton_steps; ++it) {
    if (cur.norm2 <= settings.realtime_tolerance && !cur_exact) {
      evaluate(cur, kappa);  // a convergence is only reported on an evaluated residual
      cur_exact = true;
      if (!best_is_cur && cur.norm2 < best.norm2) best_is_cur = true;
    }
    if (cur.norm2 <= settings.realtime_tolerance) break;  // the barrier problem is solved
    ++info.factorizations;
    if (!factor_newton()) {
      info.status = SolverStatus::numerical_failure;
      info.detail = "Riccati factorisation failed (reduced Hessian not positive definite)";
      break;
    }
    // The residual as gradient: dpi and dy are the multiplier steps.
    solve_newton(cur.rx, cur.ru, cur.rt, cur.e, cur.eg, dx, du, dt, dpi, dy);
    if (!step_finite()) {
      info.status = SolverStatus::numerical_failure;
      info.detail = "Newton step not finite";
      break;
    }
    bool accepted = false;
    const double t = realtime_line_search(1.0, kappa, accepted);
    if (!accepted && best_is_cur) {
      copy_point(cur, best, false);
      best_is_cur = false;
    }
    realtime_move(t, kappa);
    cur_exact = false;
    if (!best_is_cur && cur.norm2 < best.norm2) best_is_cur = true;
  }
  if (best_is_cur) copy_point(cur, best, false);
  info.iterations = it;
  // Barrier estimates of the bound multipliers: lam = kappa / slack (0 on unbounded blocks).
  for (std::size_t k = 1; k <= N; ++k)
    if (!x_bounded[k]) {
      best.lam_lbx[k].setZero();
      best.lam_ubx[k].setZero();
    }
  for_each_bounded_block([&](Kind kind, std::size_t k) {
    VectorXd &lam_lower = best.lam_lower(kind)[k], &lam_upper = best.lam_upper(kind)[k];
    const VectorXd& z = best.z(kind)[k];
    lam_lower.setZero();
    lam_upper.setZero();
    for_each_finite_bound(lb(kind)[k], ub(kind)[k], [&](Index i, Side side) {
      (side.lower ? lam_lower : lam_upper)[i] = kappa / side.slack(z[i]);
    });
  });
  // The returned residuals are evaluated (the bound multipliers do not enter the barrier residual).
  evaluate(best, kappa);
  const Kkt kkt = unscaled_kkt(best, true);
  report(info, kkt);
  // Without bounds the barrier problem is the QP itself, and a converged iterate may meet the accurate
  // criteria; with bounds its gap m kappa keeps it approximate.
  if (info.status == SolverStatus::approximate && kkt.met(settings.tolerance))
    info.status = SolverStatus::solved;
  info.best_iterate_returned = info.status == SolverStatus::numerical_failure;
  return info;
}

}  // namespace semiactive::solver::detail
