// Residuals of the FMPC solver: the objective, stationarity and dynamics residuals, complementarity, the KKT
// conditions in the caller's units, and the primal infeasibility certificate.
#include <algorithm>
#include <cmath>

#include "fmpc_workspace.hpp"

namespace semiactive::solver::detail {

void copy_point(const Iterate& from, Iterate& to, bool bound_duals) {
  for (std::size_t k = 0; k < from.x.size(); ++k) {
    to.x[k] = from.x[k];
    if (from.general) {
      to.t[k] = from.t[k];
      to.y[k] = from.y[k];
    }
    if (bound_duals) {
      to.lam_lbx[k] = from.lam_lbx[k];
      to.lam_ubx[k] = from.lam_ubx[k];
      if (from.general) {
        to.lam_lg[k] = from.lam_lg[k];
        to.lam_ug[k] = from.lam_ug[k];
      }
    }
    if (k + 1 == from.x.size()) break;
    to.u[k] = from.u[k];
    to.pi[k] = from.pi[k];
    if (bound_duals) {
      to.lam_lbu[k] = from.lam_lbu[k];
      to.lam_ubu[k] = from.lam_ubu[k];
    }
  }
  to.norm2 = from.norm2;
  to.rd_inf = from.rd_inf;
  to.rp_inf = from.rp_inf;
  to.mu = from.mu;
}

void FmpcWorkspace::general_rows(Iterate& it) const {
  for (std::size_t k = 0; k <= N; ++k) {
    if (it.eg[k].size() == 0) continue;
    it.eg[k] = -it.t[k];
    add_product(it.eg[k], Cs[k], it.x[k]);
    if (k < N) add_product(it.eg[k], Ds[k], it.u[k]);
  }
}

// Objective gradient (plus kappa * barrier gradient if kappa > 0), defects and stationarity residuals
// r = g + C'pi + Cg'y (and -y + barrier for the slacks). In real-time mode also their 2-norm; in accurate
// mode the caller adds the bound multipliers.
void FmpcWorkspace::evaluate(Iterate& it, double kappa) {
  using detail::gemv;
  using detail::Op;
  const Index nx = dims.nx, nu = dims.nu, nxp = pd.nxp, nup = pd.nup;
  for (std::size_t k = 0; k < N; ++k) {
    it.e[k] = b[k] - it.x[k + 1];
    gemv<Op::add>(it.e[k].data(), nx, pd.A[k].data(), nxp, it.x[k].data(), nx);
    gemv<Op::add>(it.e[k].data(), nx, pd.B[k].data(), nxp, it.u[k].data(), nu);
    it.gu[k] = r[k];
    gemv<Op::add>(it.gu[k].data(), nu, pd.R[k].data(), nup, it.u[k].data(), nu);
    gemv<Op::add>(it.gu[k].data(), nu, pd.S[k].data(), nup, it.x[k].data(), nx);
  }
  for (std::size_t k = 1; k <= N; ++k) {
    it.gx[k] = q[k];
    gemv<Op::add>(it.gx[k].data(), nx, pd.Q[k].data(), nxp, it.x[k].data(), nx);
    if (k < N) gemv<Op::add>(it.gx[k].data(), nx, pd.St[k].data(), nxp, it.u[k].data(), nu);
  }
  if (has_general) {
    general_rows(it);
    for (std::size_t k = 0; k <= N; ++k) it.rt[k] = -it.y[k];
  }
  if (kappa > 0) {
    // The barrier's gradient goes into g (inputs, states) or r (slacks), its Hessian into sigma.
    for_each_bounded_block([&](Kind kind, std::size_t k) {
      VectorXd& g = kind == Kind::input ? it.gu[k] : (kind == Kind::state ? it.gx[k] : it.rt[k]);
      VectorXd& bg = barrier_gradient(kind)[k];
      VectorXd& h = sigma(kind)[k];
      const VectorXd& z = it.z(kind)[k];
      bg.setZero();
      h.setZero();
      for_each_finite_bound(lb(kind)[k], ub(kind)[k], [&](Index i, Side side) {
        const double s = 1.0 / side.slack(z[i]);
        bg[i] -= side.sign * kappa * s;
        h[i] += kappa * s * s;
      });
      g += bg;
    });
  }
  double n2 = 0.0, rp = 0.0, rd = 0.0;
  for (std::size_t k = 0; k < N; ++k) {
    it.ru[k] = it.gu[k];
    gemv<Op::add>(it.ru[k].data(), nu, pd.Bt[k].data(), nup, it.pi[k].data(), nx);
    if (has_general) add_transposed_product(it.ru[k], Ds[k], it.y[k]);
    n2 += it.ru[k].squaredNorm() + it.e[k].squaredNorm();
    rp = std::max(rp, it.e[k].lpNorm<Eigen::Infinity>());
    rd = std::max(rd, it.ru[k].lpNorm<Eigen::Infinity>());
  }
  for (std::size_t k = 1; k <= N; ++k) {
    it.rx[k] = it.gx[k] - it.pi[k - 1];
    if (k < N) gemv<Op::add>(it.rx[k].data(), nx, pd.At[k].data(), nxp, it.pi[k].data(), nx);
    if (has_general) add_transposed_product(it.rx[k], Cs[k], it.y[k]);
    n2 += it.rx[k].squaredNorm();
    rd = std::max(rd, it.rx[k].lpNorm<Eigen::Infinity>());
  }
  if (has_general)
    for (std::size_t k = 0; k <= N; ++k) {
      n2 += it.rt[k].squaredNorm() + it.eg[k].squaredNorm();
      rp = std::max(rp, it.eg[k].lpNorm<Eigen::Infinity>());
      rd = std::max(rd, it.rt[k].lpNorm<Eigen::Infinity>());
    }
  it.norm2 = std::sqrt(n2);
  it.rp_inf = rp;
  it.rd_inf = rd;
}

void FmpcWorkspace::add_bound_multipliers(Iterate& it) {
  double rd = 0.0;
  for (std::size_t k = 0; k < N; ++k) {
    it.ru[k] += it.lam_ubu[k] - it.lam_lbu[k];
    rd = std::max(rd, it.ru[k].lpNorm<Eigen::Infinity>());
  }
  for (std::size_t k = 1; k <= N; ++k) {
    it.rx[k] += it.lam_ubx[k] - it.lam_lbx[k];
    rd = std::max(rd, it.rx[k].lpNorm<Eigen::Infinity>());
  }
  if (has_general)
    for (std::size_t k = 0; k <= N; ++k) {
      it.rt[k] += it.lam_ug[k] - it.lam_lg[k];
      rd = std::max(rd, it.rt[k].lpNorm<Eigen::Infinity>());
    }
  it.rd_inf = rd;
  it.mu = complementarity(it);
}

double FmpcWorkspace::complementarity(const Iterate& it) const {
  if (n_bounds == 0) return 0.0;
  double sum = 0.0;
  for_each_bounded_block([&](Kind kind, std::size_t k) {
    const VectorXd &z = it.z(kind)[k], &lam_lower = it.lam_lower(kind)[k], &lam_upper = it.lam_upper(kind)[k];
    for_each_finite_bound(lb(kind)[k], ub(kind)[k], [&](Index i, Side side) {
      sum += side.slack(z[i]) * (side.lower ? lam_lower[i] : lam_upper[i]);
    });
  });
  return sum / static_cast<double>(n_bounds);
}

// The objective at `it` from the gradients its last evaluate() formed: stage by stage 1/2 x'(g_x + q) +
// 1/2 u'(g_u + r), g the objective's own gradient (real-time mode's evaluate() adds the barrier's to it),
// and for the fixed x_0 its gradient Q_0 x_0 + S_0'u_0 + q_0 formed here.
double FmpcWorkspace::scaled_objective(const Iterate& it) {
  const bool barrier = settings.mode == SolveMode::real_time;
  gx0 = q[0];
  detail::gemv<detail::Op::add>(gx0.data(), dims.nx, pd.Q[0].data(), pd.nxp, it.x[0].data(), dims.nx);
  detail::gemv<detail::Op::add>(gx0.data(), dims.nx, pd.St[0].data(), pd.nxp, it.u[0].data(), dims.nu);
  double f = 0.5 * it.x[0].dot(gx0 + q[0]);
  for (std::size_t k = 0; k < N; ++k)
    f += 0.5 * (barrier ? it.u[k].dot(it.gu[k] - bu[k] + r[k]) : it.u[k].dot(it.gu[k] + r[k]));
  for (std::size_t k = 1; k <= N; ++k)
    f += 0.5 * (barrier ? it.x[k].dot(it.gx[k] - bx[k] + q[k]) : it.x[k].dot(it.gx[k] + q[k]));
  return f;
}

// The KKT conditions in the caller's units at an evaluated iterate (evaluate(), and in accurate mode
// add_bound_multipliers(), of `it`; barrier: real-time mode, whose gradient carries the barrier's and whose
// bound multipliers are kappa / slack). A scaled variable zs = z / d has the scaled residual cost * d * r, so
// the caller's stationarity residual is rs / (cost d) and the defect of a row scaled by d is d * es.
Kkt FmpcWorkspace::unscaled_kkt(const Iterate& it, bool barrier) {
  Kkt kkt;
  double x_size = x_scale.cwiseProduct(it.x[0]).lpNorm<Eigen::Infinity>(), b_size = 0.0;
  for (std::size_t k = 0; k < N; ++k) {
    kkt.primal = std::max(kkt.primal, it.e[k].cwiseAbs().cwiseProduct(x_scale).maxCoeff());
    x_size = std::max(x_size, it.x[k + 1].cwiseAbs().cwiseProduct(x_scale).maxCoeff());
    b_size = std::max(b_size, b[k].cwiseAbs().cwiseProduct(x_scale).maxCoeff());
  }
  if (has_general)
    for (std::size_t k = 0; k <= N; ++k)
      for (Index i = 0; i < it.eg[k].size(); ++i) {
        kkt.primal = std::max(kkt.primal, std::abs(it.eg[k][i]) * row_scale[k][i]);
        x_size = std::max(x_size, std::abs(it.t[k][i]) * row_scale[k][i]);
      }
  // Stationarity r = g + C'pi + (bound terms), g = H z + q the objective's own gradient. Its size is that of
  // the largest of its terms (H z, q, the multiplier terms B'pi, A'pi, pi, C'y and the bound multipliers), as
  // OSQP measures it: a residual at the rounding of its terms is then small, whatever cancels in their sum.
  double term_size = 0.0, zg = 0.0;
  auto stationarity = [&](const VectorXd& z, const VectorXd& res, const VectorXd& grad, const VectorXd& lin,
                          const VectorXd& bound_term, const VectorXd* previous_pi, const VectorXd& d) {
    for (Index i = 0; i < z.size(); ++i) {
      const double to_caller = 1.0 / (cost * d[i]);
      // r = g + (B'pi or A'pi - pi_prev, and C'y) + bound term: the multiplier terms are what is left.
      const double dyn = res[i] - grad[i] - bound_term[i];
      const double prev = previous_pi ? std::abs((*previous_pi)[i]) : 0.0;
      kkt.dual = std::max(kkt.dual, std::abs(res[i]) * to_caller);
      term_size = std::max({term_size, std::abs(grad[i] - lin[i]) * to_caller, std::abs(lin[i]) * to_caller,
                            std::abs(bound_term[i]) * to_caller, (std::abs(dyn) + prev) * to_caller});
      zg += z[i] * grad[i];
    }
  };
  // The bound term of the stationarity, lam_u - lam_l (accurate mode) or the barrier gradient (real time,
  // whose evaluated gradient includes it), and the objective's own gradient.
  auto split = [barrier](VectorXd& bound_term, VectorXd& grad, const VectorXd& evaluated, const VectorXd& bar,
                         const VectorXd& lam_lower, const VectorXd& lam_upper) {
    if (barrier) {
      bound_term = bar;
      grad = evaluated - bar;
    } else {
      bound_term = lam_upper - lam_lower;
      grad = evaluated;
    }
  };
  for (std::size_t k = 0; k < N; ++k) {
    split(bound_scratch_u, grad_scratch_u, it.gu[k], bu[k], it.lam_lbu[k], it.lam_ubu[k]);
    stationarity(it.u[k], it.ru[k], grad_scratch_u, r[k], bound_scratch_u, nullptr, u_scale);
  }
  for (std::size_t k = 1; k <= N; ++k) {
    split(bound_scratch_x, grad_scratch_x, it.gx[k], bx[k], it.lam_lbx[k], it.lam_ubx[k]);
    stationarity(it.x[k], it.rx[k], grad_scratch_x, q[k], bound_scratch_x, &it.pi[k - 1], x_scale);
  }
  // Slacks: r_t = -y + bound term (no objective).
  if (has_general)
    for (std::size_t k = 0; k <= N; ++k)
      for (Index i = 0; i < it.rt[k].size(); ++i) {
        const double to_caller = 1.0 / (cost * row_scale[k][i]);
        const double bound_term = barrier ? bt[k][i] : it.lam_ug[k][i] - it.lam_lg[k][i];
        kkt.dual = std::max(kkt.dual, std::abs(it.rt[k][i]) * to_caller);
        term_size = std::max({term_size, std::abs(it.y[k][i]) * to_caller, std::abs(bound_term) * to_caller});
      }
  kkt.gap = static_cast<double>(n_bounds) * complementarity(it) / cost;
  const double f = scaled_objective(it) / cost;
  auto relative = [](double v, double of) { return v == 0.0 ? 0.0 : v / std::max(of, 1e-300); };
  // Each residual is relative to the larger of the iterate's own sizes and the problem's: the scaling makes
  // the data of order one, so a state of unit scaled size is x_scale (caller's units) and the objective over
  // unit scaled variables is 1 / cost. An optimum at zero (x0 = 0, b = 0: f* = 0) is then judged against the
  // problem's scale, not against the rounding left in an objective of 1e-17.
  const double state_scale = x_scale.size() > 0 ? x_scale.maxCoeff() : 1.0;
  kkt.rel_primal = relative(kkt.primal, std::max({x_size, b_size, state_scale}));
  kkt.rel_dual = relative(kkt.dual, term_size);
  kkt.rel_gap = relative(kkt.gap, std::max({std::abs(f), std::abs(zg / cost), 1.0 / cost}));
  return kkt;
}

// Farkas: with multipliers y = (pi, y_g, lam_l, lam_u >= 0) of the (scaled) constraints C z + c = 0, lb <= z
// <= ub (z: inputs, states and slacks), every feasible z has 0 >= D + z'(C'y - lam_l + lam_u), D = y'c +
// lam_l'lb - lam_u'ub. So D > ||z||_1 ||C'y - lam_l + lam_u||_inf rules out every feasible z of that size; an
// interior-point method on an infeasible problem drives y there (its multipliers grow without bound while
// C'y - lam stays near -g). The size allowed is 1e6 times the data's (scaled, of order one), so only a
// problem whose every solution would be a million times larger than its data is called infeasible. `it` is
// evaluated (with its multipliers).
bool FmpcWorkspace::primal_infeasibility_certificate(const Iterate& it) {
  double D = 0.0, H = 0.0, size = x0.lpNorm<Eigen::Infinity>();
  Index n = 0;
  for_each_bounded_block([&](Kind kind, std::size_t k) {
    const VectorXd &lam_lower = it.lam_lower(kind)[k], &lam_upper = it.lam_upper(kind)[k];
    for_each_finite_bound(lb(kind)[k], ub(kind)[k], [&](Index i, Side side) {
      D += side.sign * (side.lower ? lam_lower[i] : lam_upper[i]) * side.bound;
      size = std::max(size, std::abs(side.bound));
    });
  });
  // C'y - lam_l + lam_u: the stationarity residual without the objective's gradient, over all variables.
  auto column_terms = [&](const VectorXd& res, const VectorXd* grad) {
    for (Index i = 0; i < res.size(); ++i) H = std::max(H, std::abs(res[i] - (grad ? (*grad)[i] : 0.0)));
    n += res.size();
  };
  for (std::size_t k = 0; k < N; ++k) {
    // c_k: b_k, and A_0 x_0 for the first stage (x_0 is fixed); the general rows of stage 0 hold C_0 x_0.
    D += it.pi[k].dot(b[k]);
    size = std::max(size, b[k].lpNorm<Eigen::Infinity>());
    column_terms(it.ru[k], &it.gu[k]);
    column_terms(it.rx[k + 1], &it.gx[k + 1]);
  }
  if (has_general) {
    for (std::size_t k = 0; k <= N; ++k) column_terms(it.rt[k], nullptr);
    for (Index i = 0; i < it.y[0].size(); ++i) D += it.y[0][i] * Cs[0].row(i).dot(it.x[0]);
  }
  ax0.setZero();
  detail::gemv<detail::Op::add>(ax0.data(), dims.nx, pd.A[0].data(), pd.nxp, it.x[0].data(), dims.nx);
  D += it.pi[0].dot(ax0);
  const double z_max = 1e6 * std::max(1.0, size);
  return D > 0 && D > static_cast<double>(n) * z_max * H;
}

void FmpcWorkspace::report(FmpcInfo& info, const Kkt& kkt) const {
  info.primal_residual = kkt.primal;
  info.dual_residual = kkt.dual;
  info.duality_gap = kkt.gap;
  info.relative_primal_residual = kkt.rel_primal;
  info.relative_dual_residual = kkt.rel_dual;
  info.relative_duality_gap = kkt.rel_gap;
}

}  // namespace semiactive::solver::detail
