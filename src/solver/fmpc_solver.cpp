#include "semiactive/solver/fmpc_solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#include "fmpc_workspace.hpp"

#ifdef EIGEN_RUNTIME_NO_MALLOC
#define SEMIACTIVE_NO_MALLOC_SCOPE ::semiactive::solver::detail::NoMallocScope no_malloc_scope
namespace semiactive::solver::detail {
struct NoMallocScope {
  NoMallocScope() { Eigen::internal::set_is_malloc_allowed(false); }
  ~NoMallocScope() { Eigen::internal::set_is_malloc_allowed(true); }
};
}  // namespace semiactive::solver::detail
#else
#define SEMIACTIVE_NO_MALLOC_SCOPE
#endif

namespace semiactive::solver {
namespace detail {

void project_inside(VectorXd& z, const VectorXd& lb, const VectorXd& ub, double margin) {
  for (Index i = 0; i < z.size(); ++i) {
    const bool hl = std::isfinite(lb[i]), hu = std::isfinite(ub[i]);
    if (hl && hu) {
      const double m = std::min(margin, 0.25 * (ub[i] - lb[i]));
      z[i] = std::clamp(z[i], lb[i] + m, ub[i] - m);
    } else if (hl) {
      z[i] = std::max(z[i], lb[i] + margin);
    } else if (hu) {
      z[i] = std::min(z[i], ub[i] - margin);
    }
  }
}

FmpcWorkspace::FmpcWorkspace(const QpDimensions& d, const FmpcSettings& s)
    : dims(d),
      settings(s),
      N(static_cast<std::size_t>(d.N)),
      b(vectors(N, d.nx)),
      q(vectors(N + 1, d.nx)),
      r(vectors(N, d.nu)),
      lbx(vectors(N + 1, d.nx)),
      ubx(vectors(N + 1, d.nx)),
      lbu(vectors(N, d.nu)),
      ubu(vectors(N, d.nu)),
      lg(row_vectors(d)),
      ug(row_vectors(d)),
      x0(d.nx),
      x_scale(VectorXd::Ones(d.nx)),
      u_scale(VectorXd::Ones(d.nu)),
      x_scale_inv(VectorXd::Ones(d.nx)),
      row_scale(row_vectors(d)),
      Cs(),
      Ds(),
      has_general(d.ng > 0 || d.ng_terminal > 0),
      x_bounded(N + 1, false),
      pd(d.N, d.nx, d.nu),
      hessian_check(d.nx, d.nu),
      equilibration(d.nx, d.nu),
      written_x_scale(d.nx),
      written_u_scale(d.nu),
      cur(d),
      trial(d),
      best(d),
      sx(vectors(N + 1, d.nx)),
      su(vectors(N, d.nu)),
      st(row_vectors(d)),
      dx(vectors(N + 1, d.nx)),
      du(vectors(N, d.nu)),
      dt(row_vectors(d)),
      dxa(vectors(N + 1, d.nx)),
      dua(vectors(N, d.nu)),
      dta(row_vectors(d)),
      dpi(vectors(N, d.nx)),
      dy(row_vectors(d)),
      hx(vectors(N + 1, d.nx)),
      hu(vectors(N, d.nu)),
      ht(row_vectors(d)),
      bx(vectors(N + 1, d.nx)),
      bu(vectors(N, d.nu)),
      bt(row_vectors(d)),
      riccati(d.N, d.nx, d.nu),
      paired(d.N, d.nx, d.nu),
      general_terms(has_general ? d.N : 0, has_general ? d.nx : 0, has_general ? d.nu : 0),
      hx_rows(vectors(has_general ? N + 1 : 0, d.nx)),
      hu_rows(vectors(has_general ? N : 0, d.nu)),
      row_scratch(row_vectors(d)),
      gx0(d.nx),
      ax0(d.nx),
      bound_scratch_x(d.nx),
      grad_scratch_x(d.nx),
      bound_scratch_u(d.nu),
      grad_scratch_u(d.nu),
      solution(d) {
  for (std::size_t k = 0; k <= N; ++k) {
    Cs.push_back(MatrixXd::Zero(d.rows(static_cast<Index>(k)), d.nx));
    if (k < N) Ds.push_back(MatrixXd::Zero(d.ng, d.nu));
    row_scale[k].setOnes();
  }
}

void FmpcWorkspace::initial_point(const OcpQpSolution* warm) {
  const double margin = warm ? settings.interior_margin : std::max(settings.interior_margin, 0.1);
  const OcpQpSolution* warm_duals = warm && warm->has_duals ? warm : nullptr;
  initial_primal(warm, margin);
  initial_equality_multipliers(warm_duals);
  initial_bound_multipliers(warm_duals);
  // Centring of warm duals: the multipliers of the bounds a warm solution had active are large, the others
  // small, so after the primal projection the products slack * multiplier spread over orders of magnitude and
  // the first steps are short. Raising the small ones to a fraction of the mean keeps the active set's
  // information (the large multipliers) and centres the rest.
  if (warm_duals && settings.mode == SolveMode::accurate && settings.warm_dual_floor > 0 && n_bounds > 0)
    raise_bound_multipliers(settings.warm_dual_floor * complementarity(cur));
}

void FmpcWorkspace::initial_primal(const OcpQpSolution* warm, double margin) {
  Iterate& it = cur;
  it.x[0] = x0;
  if (warm) {
    for (std::size_t k = 0; k < N; ++k) {
      it.u[k] = warm->u[k].cwiseQuotient(u_scale);
      it.x[k + 1] = warm->x[k + 1].cwiseQuotient(x_scale);
    }
  } else {
    for (std::size_t k = 0; k < N; ++k) {
      it.u[k].setZero();
      project_inside(it.u[k], lbu[k], ubu[k], margin);
      it.x[k + 1] = b[k];
      detail::gemv<detail::Op::add>(it.x[k + 1].data(), dims.nx, pd.A[k].data(), pd.nxp, it.x[k].data(),
                                    dims.nx);
      detail::gemv<detail::Op::add>(it.x[k + 1].data(), dims.nx, pd.B[k].data(), pd.nxp, it.u[k].data(),
                                    dims.nu);
    }
  }
  for (std::size_t k = 0; k < N; ++k) project_inside(it.u[k], lbu[k], ubu[k], margin);
  for (std::size_t k = 1; k <= N; ++k) project_inside(it.x[k], lbx[k], ubx[k], margin);
  // Slacks of the general rows: their values at (x, u), pushed inside their bounds (infeasible start: the
  // rows' defects C x + D u - t need not vanish, as the dynamics' need not).
  if (has_general)
    for (std::size_t k = 0; k <= N; ++k) {
      it.t[k].setZero();
      add_product(it.t[k], Cs[k], it.x[k]);
      if (k < N) add_product(it.t[k], Ds[k], it.u[k]);
      project_inside(it.t[k], lg[k], ug[k], margin);
    }
}

void FmpcWorkspace::initial_equality_multipliers(const OcpQpSolution* warm) {
  Iterate& it = cur;
  if (has_general)
    for (std::size_t k = 0; k <= N; ++k) {
      if (warm)  // at a solution y = lam_ug - lam_lg
        it.y[k] = cost * row_scale[k].cwiseProduct(warm->lam_ug[k] - warm->lam_lg[k]);
      else
        it.y[k].setZero();
    }
  for (std::size_t k = 0; k < N; ++k) {
    if (warm) {
      it.pi[k] = cost * x_scale.cwiseProduct(warm->pi[k]);
    } else {
      it.pi[k].setZero();
    }
  }
}

void FmpcWorkspace::initial_bound_multipliers(const OcpQpSolution* warm) {
  // Bound multipliers (used by accurate mode): warm duals floored, else centred at mu0. A scaled multiplier
  // of a variable of scale d is cost * d times the caller's.
  Iterate& it = cur;
  const bool accurate = settings.mode == SolveMode::accurate;
  auto warm_lam = [&](Kind kind, std::size_t k, bool lower) -> const VectorXd* {
    if (!warm) return nullptr;
    switch (kind) {
      case Kind::input:
        return lower ? &warm->lam_lbu[k] : &warm->lam_ubu[k];
      case Kind::state:
        return lower ? &warm->lam_lbx[k] : &warm->lam_ubx[k];
      case Kind::general:
        return lower ? &warm->lam_lg[k] : &warm->lam_ug[k];
    }
    return nullptr;
  };
  for (std::size_t k = 0; k <= N; ++k) {
    it.lam_lbx[k].setZero();
    it.lam_ubx[k].setZero();
  }
  for_each_bounded_block([&](Kind kind, std::size_t k) {
    VectorXd &lam_lower = it.lam_lower(kind)[k], &lam_upper = it.lam_upper(kind)[k];
    const VectorXd& z = it.z(kind)[k];
    lam_lower.setZero();
    lam_upper.setZero();
    const VectorXd *wl = warm_lam(kind, k, true), *wu = warm_lam(kind, k, false);
    for_each_finite_bound(lb(kind)[k], ub(kind)[k], [&](Index i, Side side) {
      const double centred = (accurate ? 0.1 : settings.kappa) / side.slack(z[i]);
      const VectorXd* w = side.lower ? wl : wu;
      double& l = bound_multiplier(it, kind, k, i, side);
      l = w ? std::max(cost * scale(kind, k, i) * (*w)[i], std::min(centred, settings.interior_margin))
            : centred;
      if (!(l > 0) || !std::isfinite(l)) l = centred;
    });
  });
}

void FmpcWorkspace::raise_bound_multipliers(double floor) {
  for_each_bounded_block([&](Kind kind, std::size_t k) {
    const VectorXd& z = cur.z(kind)[k];
    for_each_finite_bound(lb(kind)[k], ub(kind)[k], [&](Index i, Side side) {
      double& l = bound_multiplier(cur, kind, k, i, side);
      l = std::max(l, floor / side.slack(z[i]));
    });
  });
}

void FmpcWorkspace::write_solution(const Iterate& it) {
  const double inv_cost = 1.0 / cost;
  for (std::size_t k = 0; k <= N; ++k) {
    solution.x[k] = x_scale.cwiseProduct(it.x[k]);
    if (k >= 1) {
      solution.lam_lbx[k] = inv_cost * it.lam_lbx[k].cwiseQuotient(x_scale);
      solution.lam_ubx[k] = inv_cost * it.lam_ubx[k].cwiseQuotient(x_scale);
    } else {
      solution.lam_lbx[0].setZero();
      solution.lam_ubx[0].setZero();
    }
    if (has_general) {
      solution.lam_lg[k] = inv_cost * it.lam_lg[k].cwiseQuotient(row_scale[k]);
      solution.lam_ug[k] = inv_cost * it.lam_ug[k].cwiseQuotient(row_scale[k]);
    }
    if (k < N) {
      solution.u[k] = u_scale.cwiseProduct(it.u[k]);
      solution.pi[k] = inv_cost * it.pi[k].cwiseQuotient(x_scale);
      solution.lam_lbu[k] = inv_cost * it.lam_lbu[k].cwiseQuotient(u_scale);
      solution.lam_ubu[k] = inv_cost * it.lam_ubu[k].cwiseQuotient(u_scale);
    }
  }
  solution.has_duals = true;
}

}  // namespace detail

namespace {

void validate_settings(const FmpcSettings& s) {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("FmpcSettings: ") + what);
  };
  require(std::isfinite(s.kappa) && s.kappa > 0, "kappa must be finite and > 0");
  require(s.max_newton_steps >= 1, "max_newton_steps must be >= 1");
  require(s.max_iterations >= 1, "max_iterations must be >= 1");
  require(std::isfinite(s.tolerance) && s.tolerance > 0, "tolerance must be finite and > 0");
  require(std::isfinite(s.realtime_tolerance) && s.realtime_tolerance >= 0,
          "realtime_tolerance must be >= 0");
  require(s.line_search_alpha > 0 && s.line_search_alpha < 0.5, "line_search_alpha must be in (0, 0.5)");
  require(s.line_search_beta > 0 && s.line_search_beta < 1, "line_search_beta must be in (0, 1)");
  require(s.max_line_search_steps >= 1, "max_line_search_steps must be >= 1");
  require(s.fraction_to_boundary > 0 && s.fraction_to_boundary < 1, "fraction_to_boundary must be in (0, 1)");
  require(s.warm_dual_floor >= 0 && s.warm_dual_floor <= 1, "warm_dual_floor must be in [0, 1]");
  require(std::isfinite(s.interior_margin) && s.interior_margin > 0,
          "interior_margin must be finite and > 0");
}

using detail::finite;

}  // namespace

FmpcSolver::FmpcSolver(const QpDimensions& dims, const FmpcSettings& settings) {
  if (!dims.valid())
    throw std::invalid_argument(
        "FmpcSolver: dimensions must satisfy N, nx, nu >= 1 and ng, ng_terminal >= 0");
  validate_settings(settings);
  w_ = std::make_unique<detail::FmpcWorkspace>(dims, settings);
}

FmpcSolver::~FmpcSolver() = default;
FmpcSolver::FmpcSolver(FmpcSolver&&) noexcept = default;
FmpcSolver& FmpcSolver::operator=(FmpcSolver&&) noexcept = default;

const OcpQpSolution& FmpcSolver::solution() const noexcept {
  return w_->solution;
}
const QpDimensions& FmpcSolver::dimensions() const noexcept {
  return w_->dims;
}
const FmpcSettings& FmpcSolver::settings() const noexcept {
  return w_->settings;
}
void FmpcSolver::set_settings(const FmpcSettings& settings) {
  validate_settings(settings);
  w_->settings = settings;
}

FmpcInfo FmpcSolver::check(const OcpQp& problem) noexcept {
  FmpcInfo info;
  info.status = SolverStatus::solved;
  w_->changed = MatrixChanges::all();
  if (!w_->check_data(problem, info)) return info;
  w_->scale_data(problem);
  w_->check_convexity(info);
  w_->hessians_rewritten = true;  // check_convexity may have used other settings than the next solve
  return info;
}

void validate(const OcpQp& problem, bool check_convexity) {
  FmpcInfo info;
  if (!problem.dims.valid()) {
    info.status = SolverStatus::invalid_dimensions;
    info.detail = "N, nx, nu must be >= 1, ng and ng_terminal >= 0";
  } else {
    FmpcSettings settings;
    settings.check_convexity = check_convexity;
    FmpcSolver solver(problem.dims, settings);
    info = solver.check(problem);
  }
  if (info.status == SolverStatus::solved) return;
  std::string what = "OcpQp: " + std::string(to_string(info.status));
  if (!info.detail.empty()) what += ": " + std::string(info.detail);
  if (info.stage >= 0) what += " (stage " + std::to_string(info.stage) + ")";
  throw std::invalid_argument(what);
}

FmpcInfo FmpcSolver::solve(const OcpQp& problem, const MatrixChanges& changed) noexcept {
  return solve_impl(problem, nullptr, changed);
}

FmpcInfo FmpcSolver::solve(const OcpQp& problem, const OcpQpSolution& warm_start,
                           const MatrixChanges& changed) noexcept {
  return solve_impl(problem, &warm_start, changed);
}

FmpcInfo FmpcSolver::solve_impl(const OcpQp& problem, const OcpQpSolution* warm,
                                const MatrixChanges& changed) noexcept {
  SEMIACTIVE_NO_MALLOC_SCOPE;
  const auto start = std::chrono::steady_clock::now();
  detail::FmpcWorkspace& w = *w_;
  FmpcInfo info;
  auto finish = [&start](FmpcInfo& i) {
    i.solve_time_us =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
    return i;
  };
  // What the blocks were last written from is unknown after a solve that stopped at the data checks: the
  // changes then accumulate (a rejected problem leaves every matrix to be taken again).
  w.changed = w.scaled_valid ? changed : MatrixChanges::all();
  if (!w.check_data(problem, info)) {
    w.scaled_valid = false;
    return finish(info);
  }
  if (warm) {
    if (!warm->has_sizes(w.dims)) {
      info.status = SolverStatus::invalid_dimensions;
      info.detail = "warm start sizes differ from the solver's dimensions";
      return finish(info);
    }
    bool ok = true;
    for (std::size_t k = 0; k < w.N && ok; ++k) {
      ok = finite(warm->u[k]) && finite(warm->x[k + 1]);
      if (warm->has_duals)
        ok = ok && finite(warm->pi[k]) && finite(warm->lam_lbu[k]) && finite(warm->lam_ubu[k]) &&
             finite(warm->lam_lbx[k + 1]) && finite(warm->lam_ubx[k + 1]);
    }
    for (std::size_t k = 0; k <= w.N && ok && warm->has_duals; ++k)
      ok = finite(warm->lam_lg[k]) && finite(warm->lam_ug[k]);
    if (!ok) {
      info.status = SolverStatus::invalid_data;
      info.detail = "warm start: NaN or Inf";
      return finish(info);
    }
  }
  w.scale_data(problem);
  if (w.hessians_rewritten || !w.checked_valid || w.checked_full != w.settings.check_convexity) {
    w.checked_valid = false;
    if (!w.check_convexity(info)) return finish(info);
    w.checked_valid = true;
    w.checked_full = w.settings.check_convexity;
    w.hessians_rewritten = false;
  }
  w.initial_point(warm);
  w.choose_newton_step();
  FmpcInfo result = w.settings.mode == SolveMode::real_time ? w.solve_realtime() : w.solve_accurate();
  w.write_solution(w.best);
  result.objective = w.scaled_objective(w.best) / w.cost;  // both modes end with evaluate(best)
  result.max_bound_violation = max_bound_violation(problem, w.solution);
  if (!std::isfinite(result.objective)) {
    result.status = SolverStatus::numerical_failure;
    result.objective = 0.0;
  }
  return finish(result);
}

}  // namespace semiactive::solver
