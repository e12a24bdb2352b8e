// Step lengths of the FMPC solver: the largest step inside the bounds, and the real-time mode's backtracking
// line search on the predicted residual.
//
// The residual along the step is predicted instead of evaluated. The Newton step solves the LQ problem with
// the residual (r, e) as gradient and defects, so it returns (dz, dpi, dy) with (H + Sigma + Delta) dz +
// C'dpi = -r, C dz = -e (H the objective Hessian, Sigma the barrier Hessian at z, Delta the regularisation
// of the factorisation, if any; z includes the general rows' slacks, C their rows). The objective gradient
// and the constraints are affine in (z, pi, y), so at z + t dz, pi + t dpi, y + t dy:
//   e(t) = (1 - t) e,   r(t) = (1 - t) r + [gb(z + t dz) - gb(z) - t Sigma dz] - t Delta dz,
// where gb is the barrier gradient: only the bounded blocks (and regularised stages) need element-wise work,
// the other entries scale by (1 - t). No matrix-vector products in the line search; the prediction differs
// from an evaluation only by the rounding of the step (and is made exact again by an evaluation before a
// convergence is reported, and for the returned iterate).
#include <algorithm>
#include <cmath>

#include "fmpc_workspace.hpp"

namespace semiactive::solver::detail {

double FmpcWorkspace::step_to_boundary(const Iterate& it, double t) {
  for_each_bounded_block([&](Kind kind, std::size_t k) {
    const VectorXd &z = it.z(kind)[k], &dz = step(kind)[k];
    for_each_finite_bound(lb(kind)[k], ub(kind)[k], [&](Index i, Side side) {
      const double ds = side.sign * dz[i];
      if (ds < 0) t = std::min(t, -side.slack(z[i]) / ds);
    });
  });
  return t;
}

namespace {

/// Entry i of the predicted residual of a bounded block at step t (z, dz, r, gb, Sigma of the block; shift:
/// Delta of the stage), and the barrier gradient and Hessian at the new point.
struct Predicted {
  double residual, gradient, hessian;
};
inline Predicted predict(double z, double dz, double res, double gb, double h, double lb, double ub,
                         double kappa, double shift, double t) {
  const double zt = z + t * dz;
  double g = 0.0, hi = 0.0;
  if (std::isfinite(lb)) {
    const double s = 1.0 / (zt - lb);
    g -= kappa * s;
    hi += kappa * s * s;
  }
  if (std::isfinite(ub)) {
    const double s = 1.0 / (ub - zt);
    g += kappa * s;
    hi += kappa * s * s;
  }
  return {(1.0 - t) * res + (g - gb - t * (h + shift) * dz), g, hi};
}

}  // namespace

double FmpcWorkspace::realtime_line_search(double t, double kappa, bool& accepted) {
  // Largest step keeping the iterate strictly inside the bounds, then backtrack on ||r||.
  t = step_to_boundary(cur, t);
  if (t < 1.0) t *= 0.99;
  // The part of ||(r, e)||^2 that scales by (1 - t)^2: the defects and the blocks of unbounded states.
  double scaled2 = 0.0;
  for (std::size_t k = 0; k < N; ++k) scaled2 += cur.e[k].squaredNorm();
  for (std::size_t k = 1; k <= N; ++k)
    if (!x_bounded[k]) scaled2 += cur.rx[k].squaredNorm();
  if (has_general)
    for (std::size_t k = 0; k <= N; ++k) scaled2 += cur.eg[k].squaredNorm();
  auto shift_of = [this](Kind kind, std::size_t k) { return kind == Kind::input ? input_shift(k) : 0.0; };
  double t_tried = t;
  accepted = false;
  for (int ls = 0; ls < settings.max_line_search_steps; ++ls) {
    double n2 = (1.0 - t) * (1.0 - t) * scaled2;
    for_each_bounded_block([&](Kind kind, std::size_t k) {
      const VectorXd &z = cur.z(kind)[k], &dz = step(kind)[k], &res = cur.r(kind)[k];
      const VectorXd &gb = barrier_gradient(kind)[k], &h = sigma(kind)[k], &lo = lb(kind)[k],
                     &hi = ub(kind)[k];
      const double shift = shift_of(kind, k);
      for (Index i = 0; i < z.size(); ++i) {
        const double ri = predict(z[i], dz[i], res[i], gb[i], h[i], lo[i], hi[i], kappa, shift, t).residual;
        n2 += ri * ri;
      }
    });
    t_tried = t;
    if (std::sqrt(n2) <= (1.0 - settings.line_search_alpha * t) * cur.norm2) {
      accepted = true;
      break;
    }
    t *= settings.line_search_beta;
  }
  return t_tried;
}

void FmpcWorkspace::realtime_move(double t, double kappa) {
  auto shift_of = [this](Kind kind, std::size_t k) { return kind == Kind::input ? input_shift(k) : 0.0; };
  for_each_bounded_block([&](Kind kind, std::size_t k) {
    VectorXd &z = cur.z(kind)[k], &res = cur.r(kind)[k], &gb = barrier_gradient(kind)[k], &h = sigma(kind)[k];
    const VectorXd &dz = step(kind)[k], &lo = lb(kind)[k], &hi = ub(kind)[k];
    const double shift = shift_of(kind, k);
    for (Index i = 0; i < z.size(); ++i) {
      const Predicted p = predict(z[i], dz[i], res[i], gb[i], h[i], lo[i], hi[i], kappa, shift, t);
      res[i] = p.residual;
      z[i] += t * dz[i];
      gb[i] = p.gradient;
      h[i] = p.hessian;
    }
  });
  double n2 = 0.0, rp = 0.0, rd = 0.0;
  for (std::size_t k = 0; k < N; ++k) {
    cur.pi[k] += t * dpi[k];
    cur.e[k] *= 1.0 - t;
    n2 += cur.ru[k].squaredNorm() + cur.e[k].squaredNorm();
    rp = std::max(rp, cur.e[k].lpNorm<Eigen::Infinity>());
    rd = std::max(rd, cur.ru[k].lpNorm<Eigen::Infinity>());
  }
  for (std::size_t k = 1; k <= N; ++k) {
    if (!x_bounded[k]) {
      cur.x[k] += t * dx[k];
      cur.rx[k] *= 1.0 - t;
    }
    n2 += cur.rx[k].squaredNorm();
    rd = std::max(rd, cur.rx[k].lpNorm<Eigen::Infinity>());
  }
  if (has_general)
    for (std::size_t k = 0; k <= N; ++k) {
      cur.y[k] += t * dy[k];
      cur.eg[k] *= 1.0 - t;
      n2 += cur.rt[k].squaredNorm() + cur.eg[k].squaredNorm();
      rp = std::max(rp, cur.eg[k].lpNorm<Eigen::Infinity>());
      rd = std::max(rd, cur.rt[k].lpNorm<Eigen::Infinity>());
    }
  cur.norm2 = std::sqrt(n2);
  cur.rp_inf = rp;
  cur.rd_inf = rd;
}

}  // namespace semiactive::solver::detail
