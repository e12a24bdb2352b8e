// Accurate mode of the FMPC solver: Mehrotra predictor-corrector primal-dual interior point, iterates inside
// the bounds.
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

FmpcInfo FmpcWorkspace::solve_accurate() {
  FmpcInfo info;
  const double tol = settings.tolerance;
  const double tau = settings.fraction_to_boundary;
  info.status = SolverStatus::IterationLimit;
  auto merit = [](const Iterate& it) { return std::max({it.rd_inf, it.rp_inf, it.mu}); };
  // The iterations stop on the scaled residuals; Solved needs the caller's KKT conditions (unscaled_kkt).
  // When the scaled ones are met first, the scaled tolerance of each condition the caller's miss is tightened
  // by the ratio they miss it by (the two differ by the scaling, a linear map), and the iterations go on.
  double tol_rd = tol, tol_rp = tol, tol_mu = tol;
  auto converged = [&](const Iterate& i) {
    return i.rd_inf <= tol_rd && i.rp_inf <= tol_rp && i.mu <= tol_mu;
  };
  int first_tightening = -1;
  constexpr int kIterationsAfterTightening = 8;
  // margin < 1 aims below the caller's tolerance (after a miss); 1 at the start, where the sizes are
  // estimates.
  auto tighten = [tol](double& scaled_tol, double scaled, double relative, double margin = 0.5) {
    if (relative > tol) scaled_tol = std::min(scaled_tol, margin * scaled * tol / relative);
  };
  evaluate(cur, 0.0);
  add_bound_multipliers(cur);
  bool cur_exact = true;
  copy_point(cur, best);
  // The scaled tolerances that match the caller's conditions at the start point (the sizes they are relative
  // to change little from a warm start to the solution), so that the steps aim at them from the start.
  {
    const Kkt start = unscaled_kkt(cur, false);
    tighten(tol_rd, cur.rd_inf, start.rel_dual, 1.0);
    tighten(tol_rp, cur.rp_inf, start.rel_primal, 1.0);
    tighten(tol_mu, cur.mu, start.rel_gap, 1.0);
  }
  // Multiplier of a side of a bound.
  auto lam = [](Iterate& i, Kind kind, std::size_t k, Index e, const Side& side) -> double& {
    return (side.lower ? i.ll(kind) : i.lu(kind))[k][e];
  };
  int it = 0;
  for (; it <= settings.max_iterations; ++it) {
    if (!cur_exact && converged(cur)) {
      evaluate(cur, 0.0);
      add_bound_multipliers(cur);
      cur_exact = true;
      if (merit(cur) < merit(best)) copy_point(cur, best);
    }
    if (converged(cur)) {
      const Kkt kkt = unscaled_kkt(cur, false);
      if (kkt.met(tol)) {
        info.status = SolverStatus::Solved;
        break;
      }
      tighten(tol_rd, cur.rd_inf, kkt.rel_dual);
      tighten(tol_rp, cur.rp_inf, kkt.rel_primal);
      tighten(tol_mu, cur.mu, kkt.rel_gap);
      if (first_tightening < 0) first_tightening = it;
    }
    // Tightened tolerances that a few more iterations do not reach are below what the Newton steps can
    // resolve on these data (their accuracy is bounded by the conditioning): stop rather than circle.
    if (first_tightening >= 0 && it - first_tightening >= kIterationsAfterTightening) {
      info.status = SolverStatus::NumericalFailure;
      info.detail = "the KKT conditions in the caller's units stay above the tolerance (accuracy limit)";
      break;
    }
    if (it == settings.max_iterations) break;
    // Complementarity Hessian lam / slack, and the predictor's (affine scaling) LQ gradient h = g + C'pi +
    // Cg'y = rd + lam_l - lam_u (the step returns dpi and dy). Blocks of states without bounds have no slacks
    // and zero bound multipliers: their sigma stays zero and the element-wise passes skip them.
    for (std::size_t k = 1; k <= N; ++k) gx[k] = cur.rx[k];
    for_each_bounded_block([&](Kind kind, std::size_t k) {
      VectorXd &h = sigma(kind)[k], &g = lq_gradient(kind)[k];
      const VectorXd& z = cur.z(kind)[k];
      h.setZero();
      g = cur.r(kind)[k];
      for_each_finite_bound(lb(kind)[k], ub(kind)[k], [&](Index i, Side side) {
        const double l = lam(cur, kind, k, i, side);
        h[i] += l / side.slack(z[i]);
        g[i] += side.sign * l;
      });
    });
    ++info.factorizations;
    if (!factor_newton()) {
      info.status = SolverStatus::NumericalFailure;
      info.detail = "Riccati factorisation failed (reduced Hessian not positive definite)";
      break;
    }
    solve_newton(gx, gu, gt, cur.e, cur.eg, dxa, dua, dta, pin, dy);
    // Step length of the affine direction; its multiplier steps dlam = -lam - lam / s ds (ds = sign dz).
    double alpha = 1.0;
    for_each_bounded_block([&](Kind kind, std::size_t k) {
      const VectorXd &z = cur.z(kind)[k], &dz = affine_step(kind)[k];
      for_each_finite_bound(lb(kind)[k], ub(kind)[k], [&](Index i, Side side) {
        const double s = side.slack(z[i]), ds = side.sign * dz[i], l = lam(cur, kind, k, i, side);
        if (ds < 0) alpha = std::min(alpha, -s / ds);
        const double d = -l - l / s * ds;
        if (d < 0) alpha = std::min(alpha, -l / d);
      });
    });
    double mu_aff = 0.0;
    for_each_bounded_block([&](Kind kind, std::size_t k) {
      const VectorXd &z = cur.z(kind)[k], &dz = affine_step(kind)[k];
      for_each_finite_bound(lb(kind)[k], ub(kind)[k], [&](Index i, Side side) {
        const double s = side.slack(z[i]), ds = side.sign * dz[i], l = lam(cur, kind, k, i, side);
        mu_aff += (s + alpha * ds) * (l + alpha * (-l - l / s * ds));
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
    // Corrector: complementarity targets c = target - ds_aff dlam_aff; LQ gradient h - sign c / s.
    for_each_bounded_block([&](Kind kind, std::size_t k) {
      const VectorXd &z = cur.z(kind)[k], &dz = affine_step(kind)[k];
      VectorXd& g = lq_gradient(kind)[k];
      for_each_finite_bound(lb(kind)[k], ub(kind)[k], [&](Index i, Side side) {
        const double s = side.slack(z[i]), ds = side.sign * dz[i], l = lam(cur, kind, k, i, side);
        const double d = -l - l / s * ds;
        g[i] -= side.sign * (target - ds * d) / s;
      });
    });
    solve_newton(gx, gu, gt, cur.e, cur.eg, dx, du, dt, pin, dy);
    if (!step_finite()) {
      info.status = SolverStatus::NumericalFailure;
      info.detail = "Newton step not finite";
      break;
    }
    // Full step: dlam = c / s - lam - lam / s ds, formed in trial's multipliers (as directions), then the
    // step length: inside the bounds and with lam + a dlam >= 0.
    double amax = step_to_boundary(cur, 1e30);  // a full Newton step when the bounds allow it
    for_each_bounded_block([&](Kind kind, std::size_t k) {
      const VectorXd &z = cur.z(kind)[k], &dz = step(kind)[k], &dza = affine_step(kind)[k];
      trial.ll(kind)[k].setZero();
      trial.lu(kind)[k].setZero();
      for_each_finite_bound(lb(kind)[k], ub(kind)[k], [&](Index i, Side side) {
        const double s = side.slack(z[i]), l = lam(cur, kind, k, i, side);
        const double dsa = side.sign * dza[i], ds = side.sign * dz[i];
        const double c = target - dsa * (-l - l / s * dsa);
        const double d = c / s - l - l / s * ds;
        lam(trial, kind, k, i, side) = d;
        if (d < 0) amax = std::min(amax, -l / d);
      });
    });
    const double a = std::min(1.0, std::max(tau, 1.0 - cur.mu) * amax);
    double rd = 0.0, rp = 0.0;
    trial.x[0] = cur.x[0];
    for (std::size_t k = 0; k < N; ++k) {
      trial.u[k] = cur.u[k] + a * du[k];
      trial.pi[k] = cur.pi[k] + a * pin[k];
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
        trial.llx[k].setZero();
        trial.lux[k].setZero();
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
      trial.ll(kind)[k] = cur.ll(kind)[k] + a * trial.ll(kind)[k];
      trial.lu(kind)[k] = cur.lu(kind)[k] + a * trial.lu(kind)[k];
    });
    trial.rd_inf = rd;
    trial.rp_inf = rp;
    trial.mu = complementarity(trial);
    std::swap(cur, trial);
    cur_exact = false;
    if (merit(cur) < merit(best)) copy_point(cur, best);
  }
  if (info.status == SolverStatus::Solved) copy_point(cur, best);
  info.iterations = it;
  if (info.status != SolverStatus::Solved) {
    // The last iterate carries the largest multipliers: the certificate, if any, is there.
    evaluate(cur, 0.0);
    add_bound_multipliers(cur);
    if (primal_infeasibility_certificate(cur)) {
      info.status = SolverStatus::PrimalInfeasible;
      info.detail = "dynamics and bounds admit no solution (multipliers form an infeasibility certificate)";
    }
  }
  evaluate(best, 0.0);
  add_bound_multipliers(best);
  const Kkt kkt = unscaled_kkt(best, false);
  report(info, kkt);
  // A failure near the optimum (a factorisation at slacks of rounding size, say) may leave a best iterate
  // that meets the criteria: it is then what Solved means.
  if (info.status != SolverStatus::Solved && info.status != SolverStatus::PrimalInfeasible && kkt.met(tol)) {
    info.status = SolverStatus::Solved;
    info.detail = {};
  }
  info.best_iterate_returned = info.status != SolverStatus::Solved;
  return info;
}

}  // namespace semiactive::solver::detail
