// Accurate mode of the FMPC solver: Mehrotra predictor-corrector primal-dual interior point, iterates inside
// the bounds. The driver reads as the algorithm (HPIPM's ipm_core split): stopping test, predictor (affine
// scaling) direction, its step length and the centring target, corrector direction, step length, update.
//
// As in real-time mode, the residuals of a new iterate are predicted, not evaluated: the Newton steps solve
// the LQ problem with the gradient h = g + C'pi + Cg'y (the stationarity residual without the bound
// multipliers), so they return dpi and dy, and the linearised stationarity and constraints then hold along
// the step,
//   rd(a) = (1 - a) rd - a Delta du,   e(a) = (1 - a) e,   e_g(a) = (1 - a) e_g
// (Delta: regularisation of the factorisation, if any); only the complementarity is evaluated element-wise.
// Convergence is only reported on evaluated residuals.
#include <algorithm>
#include <cmath>
#include <utility>

#include "fmpc_workspace.hpp"

namespace semiactive::solver::detail {

namespace {

double merit(const Iterate& it) {
  return std::max({it.rd_inf, it.rp_inf, it.mu});
}

/// The multiplier step of one bound along a direction whose slack step is ds: dlam = -lam - lam / s ds (the
/// affine scaling direction of the complementarity lam s = 0).
double affine_multiplier_step(double s, double ds, double l) {
  return -l - l / s * ds;
}

}  // namespace

// When a scaled tolerance's condition is missed in the caller's units by `relative`, the scaled tolerance is
// tightened by the ratio of the miss (the two differ by the scaling, a linear map). margin < 1 aims below the
// caller's tolerance (after a miss); 1 at the start, where the sizes are estimates.
void AccurateTolerances::tighten(double& scaled_tol, double scaled, double relative, double margin) const {
  if (relative > tol) scaled_tol = std::min(scaled_tol, margin * scaled * tol / relative);
}

void AccurateTolerances::tighten_to(const Iterate& it, const Kkt& kkt, double margin) {
  tighten(rd, it.rd_inf, kkt.rel_dual, margin);
  tighten(rp, it.rp_inf, kkt.rel_primal, margin);
  tighten(mu, it.mu, kkt.rel_gap, margin);
}

AccurateTolerances FmpcWorkspace::start_accurate() {
  AccurateTolerances tol{settings.tolerance};
  evaluate(cur, 0.0);
  add_bound_multipliers(cur);
  copy_point(cur, best);
  // The scaled tolerances that match the caller's conditions at the start point (the sizes they are relative
  // to change little from a warm start to the solution), so that the steps aim at them from the start.
  tol.tighten_to(cur, unscaled_kkt(cur, false), 1.0);
  return tol;
}

bool FmpcWorkspace::accurate_converged(AccurateTolerances& tol, bool& cur_exact, int it, FmpcInfo& info) {
  if (!cur_exact && tol.met(cur)) {
    evaluate(cur, 0.0);
    add_bound_multipliers(cur);
    cur_exact = true;
    if (merit(cur) < merit(best)) copy_point(cur, best);
  }
  // The iterations stop on the scaled residuals; solved needs the caller's KKT conditions (unscaled_kkt).
  // When the scaled ones are met first, the scaled tolerances are tightened and the iterations go on.
  if (tol.met(cur)) {
    const Kkt kkt = unscaled_kkt(cur, false);
    if (kkt.met(tol.tol)) {
      info.status = SolverStatus::solved;
      return true;
    }
    tol.tighten_to(cur, kkt);
    if (tol.first_tightening < 0) tol.first_tightening = it;
  }
  // Tightened tolerances that a few more iterations do not reach are below what the Newton steps can
  // resolve on these data (their accuracy is bounded by the conditioning): stop rather than circle.
  if (tol.first_tightening >= 0 &&
      it - tol.first_tightening >= AccurateTolerances::kIterationsAfterTightening) {
    info.status = SolverStatus::numerical_failure;
    info.detail = "the KKT conditions in the caller's units stay above the tolerance (accuracy limit)";
    return true;
  }
  return false;
}

void FmpcWorkspace::predictor_system() {
  // Complementarity Hessian lam / slack, and the predictor's (affine scaling) LQ gradient h = g + C'pi +
  // Cg'y = rd + lam_l - lam_u (the step returns dpi and dy). Blocks of states without bounds have no slacks
  // and zero bound multipliers: their sigma stays zero and the element-wise passes skip them.
  for (std::size_t k = 1; k <= N; ++k) hx[k] = cur.rx[k];
  for_each_bounded_block([&](Kind kind, std::size_t k) {
    VectorXd &h = sigma(kind)[k], &g = lq_gradient(kind)[k];
    const VectorXd& z = cur.z(kind)[k];
    h.setZero();
    g = cur.r(kind)[k];
    for_each_finite_bound(lb(kind)[k], ub(kind)[k], [&](Index i, Side side) {
      const double l = bound_multiplier(cur, kind, k, i, side);
      h[i] += l / side.slack(z[i]);
      g[i] += side.sign * l;
    });
  });
}

double FmpcWorkspace::affine_step_length() {
  double alpha = 1.0;
  for_each_bounded_block([&](Kind kind, std::size_t k) {
    const VectorXd &z = cur.z(kind)[k], &dz = affine_step(kind)[k];
    for_each_finite_bound(lb(kind)[k], ub(kind)[k], [&](Index i, Side side) {
      const double s = side.slack(z[i]), ds = side.sign * dz[i], l = bound_multiplier(cur, kind, k, i, side);
      if (ds < 0) alpha = std::min(alpha, -s / ds);
      const double d = affine_multiplier_step(s, ds, l);
      if (d < 0) alpha = std::min(alpha, -l / d);
    });
  });
  return alpha;
}

double FmpcWorkspace::centring_target(double alpha, double tol_mu) {
  double mu_aff = 0.0;
  for_each_bounded_block([&](Kind kind, std::size_t k) {
    const VectorXd &z = cur.z(kind)[k], &dz = affine_step(kind)[k];
    for_each_finite_bound(lb(kind)[k], ub(kind)[k], [&](Index i, Side side) {
      const double s = side.slack(z[i]), ds = side.sign * dz[i], l = bound_multiplier(cur, kind, k, i, side);
      mu_aff += (s + alpha * ds) * (l + alpha * affine_multiplier_step(s, ds, l));
    });
  });
  const double mu = cur.mu;
  double target = 0.0;
  if (n_bounds > 0 && mu > 0) {
    mu_aff /= static_cast<double>(n_bounds);
    const double ratio = std::clamp(mu_aff / mu, 0.0, 1.0);
    // Not below a tenth of the complementarity tolerance: once it is met, a collapse of mu to rounding
    // would only make the Newton steps inaccurate (barrier Hessians of 1e20) while the other residuals
    // still have to go.
    target = std::max(ratio * ratio * ratio * mu, std::min(mu, 0.1 * tol_mu));
  }
  return target;
}

void FmpcWorkspace::corrector_gradient(double target) {
  // Complementarity targets c = target - ds_aff dlam_aff; LQ gradient h - sign c / s.
  for_each_bounded_block([&](Kind kind, std::size_t k) {
    const VectorXd &z = cur.z(kind)[k], &dz = affine_step(kind)[k];
    VectorXd& g = lq_gradient(kind)[k];
    for_each_finite_bound(lb(kind)[k], ub(kind)[k], [&](Index i, Side side) {
      const double s = side.slack(z[i]), ds = side.sign * dz[i], l = bound_multiplier(cur, kind, k, i, side);
      const double d = affine_multiplier_step(s, ds, l);
      g[i] -= side.sign * (target - ds * d) / s;
    });
  });
}

double FmpcWorkspace::corrector_step_length(double target) {
  // Full step: dlam = c / s - lam - lam / s ds, formed in trial's multipliers (as directions), then the
  // step length: inside the bounds and with lam + a dlam >= 0.
  double amax = step_to_boundary(cur, 1e30);  // a full Newton step when the bounds allow it
  for_each_bounded_block([&](Kind kind, std::size_t k) {
    const VectorXd &z = cur.z(kind)[k], &dz = step(kind)[k], &dza = affine_step(kind)[k];
    trial.lam_lower(kind)[k].setZero();
    trial.lam_upper(kind)[k].setZero();
    for_each_finite_bound(lb(kind)[k], ub(kind)[k], [&](Index i, Side side) {
      const double s = side.slack(z[i]), l = bound_multiplier(cur, kind, k, i, side);
      const double dsa = side.sign * dza[i], ds = side.sign * dz[i];
      const double c = target - dsa * affine_multiplier_step(s, dsa, l);
      const double d = c / s - l - l / s * ds;
      bound_multiplier(trial, kind, k, i, side) = d;
      if (d < 0) amax = std::min(amax, -l / d);
    });
  });
  return std::min(1.0, std::max(settings.fraction_to_boundary, 1.0 - cur.mu) * amax);
}

void FmpcWorkspace::accurate_update(double a) {
  // trial = cur + a step, with the residuals predicted along it (the head of this file); then trial is the
  // current iterate.
  double rd = 0.0, rp = 0.0;
  trial.x[0] = cur.x[0];
  for (std::size_t k = 0; k < N; ++k) {
    trial.u[k] = cur.u[k] + a * du[k];
    trial.pi[k] = cur.pi[k] + a * dpi[k];
    const double shift = input_shift(k);
    trial.ru[k] = (1.0 - a) * cur.ru[k] - (a * shift) * du[k];
    trial.e[k] = (1.0 - a) * cur.e[k];
    rd = std::max(rd, trial.ru[k].lpNorm<Eigen::Infinity>());
    rp = std::max(rp, trial.e[k].lpNorm<Eigen::Infinity>());
  }
  for (std::size_t k = 1; k <= N; ++k) {
    trial.x[k] = cur.x[k] + a * dx[k];
    trial.rx[k] = (1.0 - a) * cur.rx[k];
    rd = std::max(rd, trial.rx[k].lpNorm<Eigen::Infinity>());
    if (!x_bounded[k]) {
      trial.lam_lbx[k].setZero();
      trial.lam_ubx[k].setZero();
    }
  }
  if (has_general)
    for (std::size_t k = 0; k <= N; ++k) {
      trial.t[k] = cur.t[k] + a * dt[k];
      trial.y[k] = cur.y[k] + a * dy[k];
      trial.rt[k] = (1.0 - a) * cur.rt[k];
      trial.eg[k] = (1.0 - a) * cur.eg[k];
      rd = std::max(rd, trial.rt[k].lpNorm<Eigen::Infinity>());
      rp = std::max(rp, trial.eg[k].lpNorm<Eigen::Infinity>());
    }
  for_each_bounded_block([&](Kind kind, std::size_t k) {
    trial.lam_lower(kind)[k] = cur.lam_lower(kind)[k] + a * trial.lam_lower(kind)[k];
    trial.lam_upper(kind)[k] = cur.lam_upper(kind)[k] + a * trial.lam_upper(kind)[k];
  });
  trial.rd_inf = rd;
  trial.rp_inf = rp;
  trial.mu = complementarity(trial);
  std::swap(cur, trial);
  if (merit(cur) < merit(best)) copy_point(cur, best);
}

void FmpcWorkspace::finish_accurate(FmpcInfo& info) {
  if (info.status == SolverStatus::solved) copy_point(cur, best);
  if (info.status != SolverStatus::solved) {
    // The last iterate carries the largest multipliers: the certificate, if any, is there.
    evaluate(cur, 0.0);
    add_bound_multipliers(cur);
    if (primal_infeasibility_certificate(cur)) {
      info.status = SolverStatus::primal_infeasible;
      info.detail = "dynamics and bounds admit no solution (multipliers form an infeasibility certificate)";
    }
  }
  evaluate(best, 0.0);
  add_bound_multipliers(best);
  const Kkt kkt = unscaled_kkt(best, false);
  report(info, kkt);
  // A failure near the optimum (a factorisation at slacks of rounding size, say) may leave a best iterate
  // that meets the criteria: it is then what solved means.
  if (info.status != SolverStatus::solved && info.status != SolverStatus::primal_infeasible &&
      kkt.met(settings.tolerance)) {
    info.status = SolverStatus::solved;
    info.detail = {};
  }
  info.best_iterate_returned = info.status != SolverStatus::solved;
}

FmpcInfo FmpcWorkspace::solve_accurate() {
  FmpcInfo info;
  info.status = SolverStatus::iteration_limit;
  AccurateTolerances tol = start_accurate();
  bool cur_exact = true;
  int it = 0;
  for (; it <= settings.max_iterations; ++it) {
    if (accurate_converged(tol, cur_exact, it, info) || it == settings.max_iterations) break;
    predictor_system();  // the Newton matrix and the predictor's right-hand side at cur
    ++info.factorizations;
    if (!factor_newton()) {
      info.status = SolverStatus::numerical_failure;
      info.detail = "Riccati factorisation failed (reduced Hessian not positive definite)";
      break;
    }
    solve_newton(hx, hu, ht, cur.e, cur.eg, dxa, dua, dta, dpi, dy);  // predictor (affine) direction
    const double target = centring_target(affine_step_length(), tol.mu);
    corrector_gradient(target);
    solve_newton(hx, hu, ht, cur.e, cur.eg, dx, du, dt, dpi, dy);  // corrector (combined) direction
    if (!step_finite()) {
      info.status = SolverStatus::numerical_failure;
      info.detail = "Newton step not finite";
      break;
    }
    accurate_update(corrector_step_length(target));
    cur_exact = false;
  }
  info.iterations = it;
  finish_accurate(info);
  return info;
}

}  // namespace semiactive::solver::detail
