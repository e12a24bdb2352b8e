#include "semiactive/solver/fmpc_solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <utility>

#include <Eigen/Cholesky>

#include "condensed_riccati.hpp"
#include "riccati_recursion.hpp"
#include "ruiz_equilibration.hpp"
#include "stage_hessian_check.hpp"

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
namespace {

using detail::Matrices;
using detail::Vectors;
using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;

Matrices matrices(std::size_t count, Index rows, Index cols) {
  return Matrices(count, MatrixXd::Zero(rows, cols));
}
Vectors vectors(std::size_t count, Index size) {
  return Vectors(count, VectorXd::Zero(size));
}

/// True when every entry is finite: x * 0 is 0 for finite x and NaN for NaN or Inf, so one vectorised sum
/// answers (cheaper than Eigen's allFinite, which is evaluated coefficient by coefficient).
template <typename Derived>
bool finite(const Eigen::DenseBase<Derived>& m) {
  return (m.derived().array() * 0.0).sum() == 0.0;
}
bool finite_or_inf_bounds(const VectorXd& v) {
  for (Index i = 0; i < v.size(); ++i)
    if (std::isnan(v[i])) return false;
  return true;
}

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

/// A primal-dual point of the scaled problem and what is evaluated at it.
struct Iterate {
  Iterate(std::size_t N, Index nx, Index nu)
      : x(vectors(N + 1, nx)),
        u(vectors(N, nu)),
        pi(vectors(N, nx)),
        llx(vectors(N + 1, nx)),
        lux(vectors(N + 1, nx)),
        llu(vectors(N, nu)),
        luu(vectors(N, nu)),
        gx(vectors(N + 1, nx)),
        gu(vectors(N, nu)),
        rx(vectors(N + 1, nx)),
        ru(vectors(N, nu)),
        e(vectors(N, nx)) {}
  Vectors x, u, pi;            // primal and dynamics multipliers
  Vectors llx, lux, llu, luu;  // bound multipliers (accurate mode)
  Vectors gx, gu;              // gradient of the objective (+ barrier in real-time mode)
  Vectors rx, ru;              // stationarity residual
  Vectors e;                   // dynamics defects A x + B u + b - x+
  double norm2 = 0.0;          // real time: ||(r, e)||_2
  double rd_inf = 0.0, rp_inf = 0.0, mu = 0.0;
};

/// Copies the point (and its residual norms); the bound multipliers only if bound_duals (real-time mode has
/// none: they are formed from the barrier at the end).
void copy_point(const Iterate& from, Iterate& to, bool bound_duals = true) {
  for (std::size_t k = 0; k < from.x.size(); ++k) {
    to.x[k] = from.x[k];
    if (!bound_duals) continue;
    to.llx[k] = from.llx[k];
    to.lux[k] = from.lux[k];
  }
  for (std::size_t k = 0; k < from.u.size(); ++k) {
    to.u[k] = from.u[k];
    to.pi[k] = from.pi[k];
    if (!bound_duals) continue;
    to.llu[k] = from.llu[k];
    to.luu[k] = from.luu[k];
  }
  to.norm2 = from.norm2;
  to.rd_inf = from.rd_inf;
  to.rp_inf = from.rp_inf;
  to.mu = from.mu;
}

/// Largest t in (0, 1] with lb < z + t dz < ub (for finite bounds), times `fraction`.
double max_step(const VectorXd& z, const VectorXd& dz, const VectorXd& lb, const VectorXd& ub, double t) {
  for (Index i = 0; i < z.size(); ++i) {
    if (dz[i] < 0 && std::isfinite(lb[i])) t = std::min(t, (lb[i] - z[i]) / dz[i]);
    if (dz[i] > 0 && std::isfinite(ub[i])) t = std::min(t, (ub[i] - z[i]) / dz[i]);
  }
  return t;
}

/// Largest t with lam + t dlam >= 0.
double max_dual_step(const VectorXd& lam, const VectorXd& dlam, double t) {
  for (Index i = 0; i < lam.size(); ++i)
    if (dlam[i] < 0) t = std::min(t, -lam[i] / dlam[i]);
  return t;
}

/// Push z inside [lb, ub] by margin (at most a quarter of the interval).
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

template <typename M>
bool same_bits(const M& a, const M& b) {
  return a.size() == b.size() &&
         std::memcmp(a.data(), b.data(), static_cast<std::size_t>(a.size()) * sizeof(double)) == 0;
}

}  // namespace

struct FmpcSolver::Workspace {
  Workspace(const QpDimensions& d, const FmpcSettings& s)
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
        x0(d.nx),
        dxs(VectorXd::Ones(d.nx)),
        dus(VectorXd::Ones(d.nu)),
        dxinv(VectorXd::Ones(d.nx)),
        cur(N, d.nx, d.nu),
        trial(N, d.nx, d.nu),
        best(N, d.nx, d.nu),
        sx(vectors(N + 1, d.nx)),
        su(vectors(N, d.nu)),
        dx(vectors(N + 1, d.nx)),
        du(vectors(N, d.nu)),
        dxa(vectors(N + 1, d.nx)),
        dua(vectors(N, d.nu)),
        pin(vectors(N, d.nx)),
        gx(vectors(N + 1, d.nx)),
        gu(vectors(N, d.nu)),
        bx(vectors(N + 1, d.nx)),
        bu(vectors(N, d.nu)),
        x_bounded(N + 1, false),
        pd(d.N, d.nx, d.nu),
        riccati(d.N, d.nx, d.nu),
        condensed(d.N, d.nx, d.nu),
        hessian_check(d.nx, d.nu),
        equilibration(d.nx, d.nu),
        scaled_A(matrices(N, d.nx, d.nx)),
        scaled_B(matrices(N, d.nx, d.nu)),
        scaled_Q(matrices(N + 1, d.nx, d.nx)),
        scaled_S(matrices(N, d.nu, d.nx)),
        scaled_R(matrices(N, d.nu, d.nu)),
        scaled_dxs(d.nx),
        scaled_dus(d.nu),
        gx0(d.nx),
        ax0(d.nx),
        bound_scratch_x(d.nx),
        grad_scratch_x(d.nx),
        bound_scratch_u(d.nu),
        grad_scratch_u(d.nu),
        solution(d) {}

  QpDimensions dims;
  FmpcSettings settings;
  std::size_t N;
  // Scaled data: x = dxs .* xs, u = dus .* us, objective multiplied by cost. The matrices are in pd.
  Vectors b, q, r, lbx, ubx, lbu, ubu;
  VectorXd x0;
  VectorXd dxs, dus, dxinv;
  double cost = 1.0;
  Index n_bounds = 0;
  // Iterates.
  Iterate cur, trial, best;
  Vectors sx, su;               // barrier / complementarity Hessian diagonal
  Vectors dx, du, dxa, dua;     // step, affine step
  Vectors pin;                  // new dynamics multipliers from the LQ solve
  Vectors gx, gu;               // LQ gradient (accurate mode)
  Vectors bx, bu;               // barrier gradient at the point last evaluated (real-time mode; with sx, su)
  std::vector<bool> x_bounded;  // x_k has some finite bound
  detail::PaddedStageData pd;   // A, B, Q, S, R again as padded blocks, with transposes (the kernels' input)
  detail::RiccatiRecursion riccati;
  // The Newton step by partial condensing (pairs of stages) when it pays off for (nx, nu) and the states it
  // eliminates have no bounds; condensed_current: its condensed data are those of the blocks in pd.
  detail::CondensedRiccati condensed;
  bool use_condensed = false, condensed_current = false;
  detail::StageHessianCheck hessian_check;
  detail::RuizEquilibration equilibration;
  bool scaled_with_scaling = true;  // settings.scale when the equilibration was last computed
  // The caller's matrices and the scaling from which the blocks of pd were last computed.
  Matrices scaled_A, scaled_B, scaled_Q, scaled_S, scaled_R;
  VectorXd scaled_dxs, scaled_dus;
  double scaled_cost = 0.0;
  bool scaled_valid = false;
  // Which of the caller's matrices differ from those of the last scaled problem (check_data finds it out;
  // an unchanged matrix is known finite, and its scaled blocks can stay), and whether the Hessian data were
  // rewritten since convexity was last established (with which settings.check_convexity).
  bool q_changed = true, a_changed = true, b_changed = true, s_changed = true, r_changed = true;
  bool hessians_rewritten = true;
  bool checked_valid = false, checked_full = false;
  VectorXd gx0;  // the objective gradient of x_0 (scaled_objective)
  VectorXd ax0;  // A_0 x_0 (primal_infeasibility_certificate)
  VectorXd bound_scratch_x, grad_scratch_x, bound_scratch_u, grad_scratch_u;  // unscaled_kkt
  OcpQpSolution solution;

  // ---------------------------------------------------------------- validation and scaling
  bool check_data(const OcpQp& p, FmpcInfo& info);
  bool check_convexity(FmpcInfo& info);
  double scaled_objective(const Iterate& it);
  void scale_data(const OcpQp& p);
  void initial_point(const OcpQpSolution* warm);
  // ---------------------------------------------------------------- the Newton step (LQ problem)
  void choose_newton_step();
  bool factor_newton();
  void solve_newton(const Vectors& g_x, const Vectors& g_u, const Vectors& defects, Vectors& step_x,
                    Vectors& step_u, Vectors& step_pi);
  double input_shift(std::size_t k) const {
    return use_condensed ? condensed.input_shift(static_cast<Index>(k))
                         : riccati.input_shift(static_cast<Index>(k));
  }
  // ---------------------------------------------------------------- iterations
  void evaluate(Iterate& it, double kappa);
  void add_bound_multipliers(Iterate& it);
  double complementarity(const Iterate& it) const;
  FmpcInfo solve_realtime();
  FmpcInfo solve_accurate();
  void write_solution(const Iterate& it, bool barrier_duals);
  // ---------------------------------------------------------------- termination, caller's units
  struct Kkt {
    double primal = 0.0, dual = 0.0, gap = 0.0;              // absolute, caller's units
    double rel_primal = 0.0, rel_dual = 0.0, rel_gap = 0.0;  // relative to the data's size
    bool met(double tol) const { return rel_primal <= tol && rel_dual <= tol && rel_gap <= tol; }
  };
  Kkt unscaled_kkt(const Iterate& it, bool barrier);
  bool primal_infeasibility_certificate(const Iterate& it);
  void report(FmpcInfo& info, const Kkt& kkt) const;
  bool step_finite() const;
};

// ------------------------------------------------------------------------------------------------
bool FmpcSolver::Workspace::check_data(const OcpQp& p, FmpcInfo& info) {
  auto fail = [&info](SolverStatus s, const char* what, std::size_t k) {
    info.status = s;
    info.detail = what;
    info.stage = static_cast<Index>(k);
    return false;
  };
  if (!(p.dims == dims) || !p.has_consistent_sizes())
    return fail(SolverStatus::InvalidDimensions, "problem sizes differ from the solver's dimensions", 0) ||
           (info.stage = -1, false);
  if (!finite(p.x0)) return fail(SolverStatus::InvalidData, "x0: NaN or Inf", 0) || (info.stage = -1, false);
  // The matrices that equal the last accepted problem's need no finiteness check (nor rescaling).
  auto differ = [this](const Matrices& source, const Matrices& last) {
    if (!scaled_valid) return true;
    for (std::size_t k = 0; k < last.size(); ++k)
      if (!same_bits(source[k], last[k])) return true;
    return false;
  };
  q_changed = differ(p.Q, scaled_Q);
  a_changed = differ(p.A, scaled_A);
  b_changed = differ(p.B, scaled_B);
  s_changed = differ(p.S, scaled_S);
  r_changed = differ(p.R, scaled_R);
  for (std::size_t k = 0; k <= N; ++k) {
    if (q_changed && !finite(p.Q[k])) return fail(SolverStatus::InvalidData, "Q: NaN or Inf", k);
    if (!finite(p.q[k])) return fail(SolverStatus::InvalidData, "q: NaN or Inf", k);
    if (k < N) {
      if (a_changed && !finite(p.A[k])) return fail(SolverStatus::InvalidData, "A: NaN or Inf", k);
      if (b_changed && !finite(p.B[k])) return fail(SolverStatus::InvalidData, "B: NaN or Inf", k);
      if (!finite(p.b[k])) return fail(SolverStatus::InvalidData, "b: NaN or Inf", k);
      if (s_changed && !finite(p.S[k])) return fail(SolverStatus::InvalidData, "S: NaN or Inf", k);
      if (r_changed && !finite(p.R[k])) return fail(SolverStatus::InvalidData, "R: NaN or Inf", k);
      if (!finite(p.r[k])) return fail(SolverStatus::InvalidData, "r: NaN or Inf", k);
      if (!finite_or_inf_bounds(p.lbu[k]) || !finite_or_inf_bounds(p.ubu[k]))
        return fail(SolverStatus::InvalidData, "lbu/ubu: NaN", k);
      for (Index i = 0; i < dims.nu; ++i) {
        if (p.lbu[k][i] == kInfinity || p.ubu[k][i] == -kInfinity)
          return fail(SolverStatus::EmptyBoundInterval, "lbu = +inf or ubu = -inf", k);
        if (!(p.lbu[k][i] < p.ubu[k][i])) return fail(SolverStatus::EmptyBoundInterval, "lbu >= ubu", k);
      }
    }
    if (k >= 1) {
      if (!finite_or_inf_bounds(p.lbx[k]) || !finite_or_inf_bounds(p.ubx[k]))
        return fail(SolverStatus::InvalidData, "lbx/ubx: NaN", k);
      for (Index i = 0; i < dims.nx; ++i) {
        if (p.lbx[k][i] == kInfinity || p.ubx[k][i] == -kInfinity)
          return fail(SolverStatus::EmptyBoundInterval, "lbx = +inf or ubx = -inf", k);
        if (!(p.lbx[k][i] < p.ubx[k][i])) return fail(SolverStatus::EmptyBoundInterval, "lbx >= ubx", k);
      }
    }
  }
  return true;
}

bool FmpcSolver::Workspace::check_convexity(FmpcInfo& info) {
  auto fail = [&info](const char* what, std::size_t k) {
    info.status = SolverStatus::NonConvex;
    info.detail = what;
    info.stage = static_cast<Index>(k);
    return false;
  };
  for (std::size_t k = 0; k < N; ++k) {
    if (!hessian_check.input_hessian_positive_definite(pd.R[k].data(), pd.nup))
      return fail("R is not positive definite", k);
    // Stage 0: x_0 is fixed, only R_0 matters.
    if (settings.check_convexity && k >= 1 &&
        !hessian_check.stage_hessian_psd(pd.Q[k].data(), pd.nxp, pd.S[k].data(), pd.nup))
      return fail("stage Hessian [R S; S' Q] is not positive semidefinite", k);
  }
  if (settings.check_convexity && !hessian_check.psd(pd.Q[N].data(), pd.nxp))
    return fail("terminal Q is not positive semidefinite", N);
  return true;
}

void FmpcSolver::Workspace::scale_data(const OcpQp& p) {
  const Index nx = dims.nx, nu = dims.nu;
  // The scales depend on the matrices only: recomputed when one of them (or the setting) changed.
  const bool matrices_changed = q_changed || a_changed || b_changed || s_changed || r_changed;
  const bool bounds_rescaled = settings.scale && equilibration.update_bound_scales(p);
  if (!scaled_valid || matrices_changed || bounds_rescaled || settings.scale != scaled_with_scaling) {
    if (settings.scale)
      equilibration.compute(p);
    else
      equilibration.set_identity();
    scaled_with_scaling = settings.scale;
  }
  dxs = equilibration.state_scale();
  dus = equilibration.input_scale();
  cost = equilibration.cost_scale();
  // Scaled data, written straight into the padded blocks (and their transposes); Hessian blocks symmetrised.
  // A matrix is rewritten only when the source of some stage or the scaling changed since it was last
  // written (in closed loop x0 and some of A, B change; the weights and usually the scaling do not), and then
  // a stage with the same source as the one before shares its block.
  const bool same_scale =
      scaled_valid && same_bits(dxs, scaled_dxs) && same_bits(dus, scaled_dus) && cost == scaled_cost;
  // One matrix of every stage: if its source or the scaling changed, each stage either shares the block of
  // the stage before (same source) or gets its own, written by write(k, source, block, transposed block).
  auto rewrite = [this, same_scale](const Matrices& source, Matrices& last, bool source_changed,
                                    detail::StageBlocks& blocks, detail::StageBlocks* transposes,
                                    auto write) {
    if (source_changed)
      for (std::size_t k = 0; k < last.size(); ++k) last[k] = source[k];  // same sizes: no allocation
    if (!source_changed && same_scale) return;
    condensed_current = false;
    for (std::size_t k = 0; k < source.size(); ++k) {
      if (k > 0 && same_bits(source[k], source[k - 1])) {
        blocks.share_previous(k);
        if (transposes) transposes->share_previous(k);
        continue;
      }
      write(source[k], blocks.own(k), transposes ? &transposes->own(k) : nullptr);
    }
  };
  dxinv = dxs.cwiseInverse();
  hessians_rewritten = hessians_rewritten || q_changed || s_changed || r_changed || !same_scale;
  rewrite(p.Q, scaled_Q, q_changed, pd.Q, nullptr, [&](const MatrixXd& pQ, MatrixXd& sQ, MatrixXd*) {
    for (Index j = 0; j < nx; ++j)
      for (Index i = 0; i < nx; ++i) sQ(i, j) = 0.5 * cost * dxs[i] * dxs[j] * (pQ(i, j) + pQ(j, i));
  });
  rewrite(p.A, scaled_A, a_changed, pd.A, &pd.At, [&](const MatrixXd& pA, MatrixXd& sA, MatrixXd* sAt) {
    for (Index j = 0; j < nx; ++j)
      for (Index i = 0; i < nx; ++i) (*sAt)(j, i) = sA(i, j) = dxinv[i] * pA(i, j) * dxs[j];
  });
  rewrite(p.B, scaled_B, b_changed, pd.B, &pd.Bt, [&](const MatrixXd& pB, MatrixXd& sB, MatrixXd* sBt) {
    for (Index j = 0; j < nu; ++j)
      for (Index i = 0; i < nx; ++i) (*sBt)(j, i) = sB(i, j) = dxinv[i] * pB(i, j) * dus[j];
  });
  rewrite(p.S, scaled_S, s_changed, pd.S, &pd.St, [&](const MatrixXd& pS, MatrixXd& sS, MatrixXd* sSt) {
    for (Index j = 0; j < nx; ++j)
      for (Index i = 0; i < nu; ++i) (*sSt)(j, i) = sS(i, j) = cost * dus[i] * pS(i, j) * dxs[j];
  });
  rewrite(p.R, scaled_R, r_changed, pd.R, nullptr, [&](const MatrixXd& pR, MatrixXd& sR, MatrixXd*) {
    for (Index j = 0; j < nu; ++j)
      for (Index i = 0; i < nu; ++i) sR(i, j) = 0.5 * cost * dus[i] * dus[j] * (pR(i, j) + pR(j, i));
  });
  for (std::size_t k = 0; k <= N; ++k) {
    q[k] = cost * dxs.cwiseProduct(p.q[k]);
    lbx[k] = p.lbx[k].cwiseQuotient(dxs);
    ubx[k] = p.ubx[k].cwiseQuotient(dxs);
    if (k == N) break;
    b[k] = p.b[k].cwiseProduct(dxinv);
    r[k] = cost * dus.cwiseProduct(p.r[k]);
    lbu[k] = p.lbu[k].cwiseQuotient(dus);
    ubu[k] = p.ubu[k].cwiseQuotient(dus);
  }
  scaled_dxs = dxs;
  scaled_dus = dus;
  scaled_cost = cost;
  scaled_valid = true;
  x0 = p.x0.cwiseQuotient(dxs);
  n_bounds = 0;
  for (std::size_t k = 0; k <= N; ++k) {
    x_bounded[k] = false;
    if (k >= 1)
      for (Index i = 0; i < dims.nx; ++i) {
        const int nb = std::isfinite(lbx[k][i]) + std::isfinite(ubx[k][i]);
        n_bounds += nb;
        if (nb > 0) x_bounded[k] = true;
      }
    if (k < N)
      for (Index i = 0; i < dims.nu; ++i) n_bounds += std::isfinite(lbu[k][i]) + std::isfinite(ubu[k][i]);
  }
}

void FmpcSolver::Workspace::initial_point(const OcpQpSolution* warm) {
  Iterate& it = cur;
  const bool accurate = settings.mode == FmpcMode::Accurate;
  const double margin = warm ? settings.interior_margin : std::max(settings.interior_margin, 0.1);
  it.x[0] = x0;
  if (warm) {
    for (std::size_t k = 0; k < N; ++k) {
      it.u[k] = warm->u[k].cwiseQuotient(dus);
      it.x[k + 1] = warm->x[k + 1].cwiseQuotient(dxs);
    }
  } else {
    for (std::size_t k = 0; k < N; ++k) {
      it.u[k].setZero();
      project_inside(it.u[k], lbu[k], ubu[k], margin);
      it.x[k + 1] = b[k];
      detail::gemv<detail::Op::Add>(it.x[k + 1].data(), dims.nx, pd.A[k].data(), pd.nxp, it.x[k].data(),
                                    dims.nx);
      detail::gemv<detail::Op::Add>(it.x[k + 1].data(), dims.nx, pd.B[k].data(), pd.nxp, it.u[k].data(),
                                    dims.nu);
    }
  }
  for (std::size_t k = 0; k < N; ++k) project_inside(it.u[k], lbu[k], ubu[k], margin);
  for (std::size_t k = 1; k <= N; ++k) project_inside(it.x[k], lbx[k], ubx[k], margin);
  const bool duals = warm && warm->has_duals;
  for (std::size_t k = 0; k < N; ++k) {
    if (duals) {
      it.pi[k] = cost * dxs.cwiseProduct(warm->pi[k]);
    } else {
      it.pi[k].setZero();
    }
  }
  // Bound multipliers (used by accurate mode): warm duals floored, else centred at mu0.
  auto init_lam = [&](VectorXd& lam, const VectorXd& z, const VectorXd& bound, bool lower, const VectorXd* wl,
                      const VectorXd& d) {
    for (Index i = 0; i < z.size(); ++i) {
      if (!std::isfinite(bound[i])) {
        lam[i] = 0.0;
        continue;
      }
      const double s = lower ? z[i] - bound[i] : bound[i] - z[i];
      const double centred = (accurate ? 0.1 : settings.kappa) / s;
      lam[i] = wl ? std::max(cost * d[i] * (*wl)[i], std::min(centred, settings.interior_margin)) : centred;
      if (!(lam[i] > 0) || !std::isfinite(lam[i])) lam[i] = centred;
    }
  };
  for (std::size_t k = 0; k <= N; ++k) {
    if (k >= 1) {
      init_lam(it.llx[k], it.x[k], lbx[k], true, duals ? &warm->lam_lbx[k] : nullptr, dxs);
      init_lam(it.lux[k], it.x[k], ubx[k], false, duals ? &warm->lam_ubx[k] : nullptr, dxs);
    } else {
      it.llx[0].setZero();
      it.lux[0].setZero();
    }
    if (k < N) {
      init_lam(it.llu[k], it.u[k], lbu[k], true, duals ? &warm->lam_lbu[k] : nullptr, dus);
      init_lam(it.luu[k], it.u[k], ubu[k], false, duals ? &warm->lam_ubu[k] : nullptr, dus);
    }
  }
  // Centring of warm duals: the multipliers of the bounds a warm solution had active are large, the others
  // small, so after the primal projection the products slack * multiplier spread over orders of magnitude and
  // the first steps are short. Raising the small ones to a fraction of the mean keeps the active set's
  // information (the large multipliers) and centres the rest.
  if (duals && accurate && settings.warm_dual_floor > 0 && n_bounds > 0) {
    const double floor = settings.warm_dual_floor * complementarity(it);
    auto raise = [floor](VectorXd& lam, const VectorXd& z, const VectorXd& bound, bool lower) {
      for (Index i = 0; i < z.size(); ++i)
        if (std::isfinite(bound[i]))
          lam[i] = std::max(lam[i], floor / (lower ? z[i] - bound[i] : bound[i] - z[i]));
    };
    for (std::size_t k = 0; k <= N; ++k) {
      if (k >= 1) {
        raise(it.llx[k], it.x[k], lbx[k], true);
        raise(it.lux[k], it.x[k], ubx[k], false);
      }
      if (k < N) {
        raise(it.llu[k], it.u[k], lbu[k], true);
        raise(it.luu[k], it.u[k], ubu[k], false);
      }
    }
  }
}

// Objective gradient (plus kappa * barrier gradient if kappa > 0), defects and stationarity residual
// r = g + C'pi. In real-time mode also its 2-norm; in accurate mode the caller adds the bound multipliers.
void FmpcSolver::Workspace::evaluate(Iterate& it, double kappa) {
  using detail::gemv;
  using detail::Op;
  const Index nx = dims.nx, nu = dims.nu, nxp = pd.nxp, nup = pd.nup;
  for (std::size_t k = 0; k < N; ++k) {
    it.e[k] = b[k] - it.x[k + 1];
    gemv<Op::Add>(it.e[k].data(), nx, pd.A[k].data(), nxp, it.x[k].data(), nx);
    gemv<Op::Add>(it.e[k].data(), nx, pd.B[k].data(), nxp, it.u[k].data(), nu);
    it.gu[k] = r[k];
    gemv<Op::Add>(it.gu[k].data(), nu, pd.R[k].data(), nup, it.u[k].data(), nu);
    gemv<Op::Add>(it.gu[k].data(), nu, pd.S[k].data(), nup, it.x[k].data(), nx);
  }
  for (std::size_t k = 1; k <= N; ++k) {
    it.gx[k] = q[k];
    gemv<Op::Add>(it.gx[k].data(), nx, pd.Q[k].data(), nxp, it.x[k].data(), nx);
    if (k < N) gemv<Op::Add>(it.gx[k].data(), nx, pd.St[k].data(), nxp, it.u[k].data(), nu);
  }
  if (kappa > 0) {
    auto barrier = [kappa](VectorXd& g, VectorXd& bg, VectorXd& h, const VectorXd& z, const VectorXd& lb,
                           const VectorXd& ub) {
      for (Index i = 0; i < z.size(); ++i) {
        double gi = 0.0, hi = 0.0;
        if (std::isfinite(lb[i])) {
          const double s = 1.0 / (z[i] - lb[i]);
          gi -= kappa * s;
          hi += kappa * s * s;
        }
        if (std::isfinite(ub[i])) {
          const double s = 1.0 / (ub[i] - z[i]);
          gi += kappa * s;
          hi += kappa * s * s;
        }
        g[i] += gi;
        bg[i] = gi;
        h[i] = hi;
      }
    };
    for (std::size_t k = 0; k < N; ++k) barrier(it.gu[k], bu[k], su[k], it.u[k], lbu[k], ubu[k]);
    for (std::size_t k = 1; k <= N; ++k) barrier(it.gx[k], bx[k], sx[k], it.x[k], lbx[k], ubx[k]);
  }
  double n2 = 0.0, rp = 0.0;
  for (std::size_t k = 0; k < N; ++k) {
    it.ru[k] = it.gu[k];
    gemv<Op::Add>(it.ru[k].data(), nu, pd.Bt[k].data(), nup, it.pi[k].data(), nx);
    n2 += it.ru[k].squaredNorm() + it.e[k].squaredNorm();
    rp = std::max(rp, it.e[k].lpNorm<Eigen::Infinity>());
  }
  for (std::size_t k = 1; k <= N; ++k) {
    it.rx[k] = it.gx[k] - it.pi[k - 1];
    if (k < N) gemv<Op::Add>(it.rx[k].data(), nx, pd.At[k].data(), nxp, it.pi[k].data(), nx);
    n2 += it.rx[k].squaredNorm();
  }
  it.norm2 = std::sqrt(n2);
  it.rp_inf = rp;
  double rd = 0.0;
  for (std::size_t k = 0; k < N; ++k) rd = std::max(rd, it.ru[k].lpNorm<Eigen::Infinity>());
  for (std::size_t k = 1; k <= N; ++k) rd = std::max(rd, it.rx[k].lpNorm<Eigen::Infinity>());
  it.rd_inf = rd;
}

void FmpcSolver::Workspace::add_bound_multipliers(Iterate& it) {
  double rd = 0.0;
  for (std::size_t k = 0; k < N; ++k) {
    it.ru[k] += it.luu[k] - it.llu[k];
    rd = std::max(rd, it.ru[k].lpNorm<Eigen::Infinity>());
  }
  for (std::size_t k = 1; k <= N; ++k) {
    it.rx[k] += it.lux[k] - it.llx[k];
    rd = std::max(rd, it.rx[k].lpNorm<Eigen::Infinity>());
  }
  it.rd_inf = rd;
  it.mu = complementarity(it);
}

double FmpcSolver::Workspace::complementarity(const Iterate& it) const {
  if (n_bounds == 0) return 0.0;
  double sum = 0.0;
  auto add = [&sum](const VectorXd& z, const VectorXd& lb, const VectorXd& ub, const VectorXd& ll,
                    const VectorXd& lu) {
    for (Index i = 0; i < z.size(); ++i) {
      if (std::isfinite(lb[i])) sum += (z[i] - lb[i]) * ll[i];
      if (std::isfinite(ub[i])) sum += (ub[i] - z[i]) * lu[i];
    }
  };
  for (std::size_t k = 0; k < N; ++k) add(it.u[k], lbu[k], ubu[k], it.llu[k], it.luu[k]);
  for (std::size_t k = 1; k <= N; ++k)
    if (x_bounded[k]) add(it.x[k], lbx[k], ubx[k], it.llx[k], it.lux[k]);
  return sum / static_cast<double>(n_bounds);
}

// The objective at `it` from the gradients its last evaluate() formed: stage by stage 1/2 x'(g_x + q) +
// 1/2 u'(g_u + r), g the objective's own gradient (real-time mode's evaluate() adds the barrier's to it),
// and for the fixed x_0 its gradient Q_0 x_0 + S_0'u_0 + q_0 formed here.
double FmpcSolver::Workspace::scaled_objective(const Iterate& it) {
  const bool barrier = settings.mode == FmpcMode::RealTime;
  gx0 = q[0];
  detail::gemv<detail::Op::Add>(gx0.data(), dims.nx, pd.Q[0].data(), pd.nxp, it.x[0].data(), dims.nx);
  detail::gemv<detail::Op::Add>(gx0.data(), dims.nx, pd.St[0].data(), pd.nxp, it.u[0].data(), dims.nu);
  double f = 0.5 * it.x[0].dot(gx0 + q[0]);
  for (std::size_t k = 0; k < N; ++k)
    f += 0.5 * (barrier ? it.u[k].dot(it.gu[k] - bu[k] + r[k]) : it.u[k].dot(it.gu[k] + r[k]));
  for (std::size_t k = 1; k <= N; ++k)
    f += 0.5 * (barrier ? it.x[k].dot(it.gx[k] - bx[k] + q[k]) : it.x[k].dot(it.gx[k] + q[k]));
  return f;
}

// Partial condensing when the settings ask for it, it saves flops at these sizes and no eliminated state has
// a bound (their barrier Hessian would change the condensed Hessian at every step).
void FmpcSolver::Workspace::choose_newton_step() {
  use_condensed = settings.partial_condensing && detail::CondensedRiccati::pays_off(dims.nx, dims.nu);
  for (std::size_t k = 1; k < N && use_condensed; ++k)
    if (x_bounded[k] && detail::CondensedRiccati::eliminated(static_cast<Index>(k), dims.N))
      use_condensed = false;
  if (use_condensed && !condensed_current) {
    condensed.condense(pd);
    condensed_current = true;
  }
}

// Factorise for the Hessian diagonal (sx, su), regularising the reduced input Hessians only if they are not
// numerically positive definite.
bool FmpcSolver::Workspace::factor_newton() {
  for (const double regularisation : {0.0, 1e-12, 1e-8}) {
    const bool ok =
        use_condensed ? condensed.factor(sx, su, regularisation) : riccati.factor(pd, sx, su, regularisation);
    if (ok) return true;
  }
  return false;
}

void FmpcSolver::Workspace::solve_newton(const Vectors& g_x, const Vectors& g_u, const Vectors& defects,
                                         Vectors& step_x, Vectors& step_u, Vectors& step_pi) {
  if (use_condensed)
    condensed.solve(pd, g_x, g_u, defects, step_x, step_u, step_pi);
  else
    riccati.solve(pd, g_x, g_u, defects, step_x, step_u, step_pi);
}

bool FmpcSolver::Workspace::step_finite() const {
  for (std::size_t k = 0; k < N; ++k)
    if (!finite(du[k]) || !finite(dx[k + 1]) || !finite(pin[k])) return false;
  return true;
}

// ------------------------------------------------------------------------------------------------
// Real-time mode: infeasible-start Newton on the barrier problem with fixed kappa (Wang & Boyd).
//
// The residual along the step is predicted instead of evaluated. The Newton step solves the LQ problem with
// the residual (r, e) as gradient and defects, so it returns (dz, dpi) with (H + Sigma + Delta) dz + C'dpi =
// -r, C dz = -e (H the objective Hessian, Sigma the barrier Hessian at z, Delta the regularisation of the
// factorisation, if any). The objective gradient and the constraints are affine in (z, pi), so at z + t dz,
// pi + t dpi:
//   e(t) = (1 - t) e,   r(t) = (1 - t) r + [gb(z + t dz) - gb(z) - t Sigma dz] - t Delta dz,
// where gb is the barrier gradient: only the bounded entries (and regularised stages) need element-wise work,
// the other entries scale by (1 - t). No matrix-vector products in the line search; the prediction differs
// from an evaluation only by the rounding of the step (and is made exact again by an evaluation before a
// convergence is reported, and for the returned iterate).
FmpcInfo FmpcSolver::Workspace::solve_realtime() {
  FmpcInfo info;
  const double kappa = settings.kappa;
  evaluate(cur, kappa);
  bool cur_exact = true;
  // The best iterate (smallest residual) is kept in `best` only when it is not the current one: an accepted
  // step decreases the residual, so the copy is needed only before a step the line search did not accept.
  bool best_is_cur = true;
  info.status = SolverStatus::Approximate;
  // Sum of squares of one block of r(t) (z, dz, r, gb, Sigma of that block; shift: Delta of the stage).
  auto predicted2 = [kappa](const VectorXd& z, const VectorXd& dz, const VectorXd& res, const VectorXd& gb,
                            const VectorXd& h, const VectorXd& lb, const VectorXd& ub, double shift,
                            double t) {
    double n2 = 0.0;
    for (Index i = 0; i < z.size(); ++i) {
      const double zt = z[i] + t * dz[i];
      double g = 0.0;
      if (std::isfinite(lb[i])) g -= kappa / (zt - lb[i]);
      if (std::isfinite(ub[i])) g += kappa / (ub[i] - zt);
      const double ri = (1.0 - t) * res[i] + (g - gb[i] - t * (h[i] + shift) * dz[i]);
      n2 += ri * ri;
    }
    return n2;
  };
  // The same block moved to t: z, r, gb and Sigma of the new point.
  auto move = [kappa](VectorXd& z, const VectorXd& dz, VectorXd& res, VectorXd& gb, VectorXd& h,
                      const VectorXd& lb, const VectorXd& ub, double shift, double t) {
    for (Index i = 0; i < z.size(); ++i) {
      const double zt = z[i] + t * dz[i];
      double g = 0.0, hi = 0.0;
      if (std::isfinite(lb[i])) {
        const double s = 1.0 / (zt - lb[i]);
        g -= kappa * s;
        hi += kappa * s * s;
      }
      if (std::isfinite(ub[i])) {
        const double s = 1.0 / (ub[i] - zt);
        g += kappa * s;
        hi += kappa * s * s;
      }
      res[i] = (1.0 - t) * res[i] + (g - gb[i] - t * (h[i] + shift) * dz[i]);
      z[i] = zt;
      gb[i] = g;
      h[i] = hi;
    }
  };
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
      info.status = SolverStatus::NumericalFailure;
      info.detail = "Riccati factorisation failed (reduced Hessian not positive definite)";
      break;
    }
    solve_newton(cur.rx, cur.ru, cur.e, dx, du, pin);  // pin: the multiplier step dpi
    if (!step_finite()) {
      info.status = SolverStatus::NumericalFailure;
      info.detail = "Newton step not finite";
      break;
    }
    // Largest step keeping the iterate strictly inside the bounds, then backtrack on ||r||.
    double t = 1.0;
    for (std::size_t k = 0; k < N; ++k) {
      t = max_step(cur.u[k], du[k], lbu[k], ubu[k], t);
      if (x_bounded[k + 1]) t = max_step(cur.x[k + 1], dx[k + 1], lbx[k + 1], ubx[k + 1], t);
    }
    if (t < 1.0) t *= 0.99;
    // The part of ||(r, e)||^2 that scales by (1 - t)^2: the defects and the blocks of unbounded states.
    double scaled2 = 0.0;
    for (std::size_t k = 0; k < N; ++k) scaled2 += cur.e[k].squaredNorm();
    for (std::size_t k = 1; k <= N; ++k)
      if (!x_bounded[k]) scaled2 += cur.rx[k].squaredNorm();
    double t_tried = t;
    bool accepted = false;
    for (int ls = 0; ls < settings.max_line_search_steps; ++ls) {
      double n2 = (1.0 - t) * (1.0 - t) * scaled2;
      for (std::size_t k = 0; k < N; ++k)
        n2 += predicted2(cur.u[k], du[k], cur.ru[k], bu[k], su[k], lbu[k], ubu[k], input_shift(k), t);
      for (std::size_t k = 1; k <= N; ++k)
        if (x_bounded[k]) n2 += predicted2(cur.x[k], dx[k], cur.rx[k], bx[k], sx[k], lbx[k], ubx[k], 0.0, t);
      t_tried = t;
      if (std::sqrt(n2) <= (1.0 - settings.line_search_alpha * t) * cur.norm2) {
        accepted = true;
        break;
      }
      t *= settings.line_search_beta;
    }
    if (!accepted && best_is_cur) {
      copy_point(cur, best, false);
      best_is_cur = false;
    }
    // Move to the (last tried) point.
    t = t_tried;
    double n2 = 0.0, rp = 0.0, rd = 0.0;
    for (std::size_t k = 0; k < N; ++k) {
      move(cur.u[k], du[k], cur.ru[k], bu[k], su[k], lbu[k], ubu[k], input_shift(k), t);
      cur.pi[k] += t * pin[k];
      cur.e[k] *= 1.0 - t;
      n2 += cur.ru[k].squaredNorm() + cur.e[k].squaredNorm();
      rp = std::max(rp, cur.e[k].lpNorm<Eigen::Infinity>());
      rd = std::max(rd, cur.ru[k].lpNorm<Eigen::Infinity>());
    }
    for (std::size_t k = 1; k <= N; ++k) {
      if (x_bounded[k]) {
        move(cur.x[k], dx[k], cur.rx[k], bx[k], sx[k], lbx[k], ubx[k], 0.0, t);
      } else {
        cur.x[k] += t * dx[k];
        cur.rx[k] *= 1.0 - t;
      }
      n2 += cur.rx[k].squaredNorm();
      rd = std::max(rd, cur.rx[k].lpNorm<Eigen::Infinity>());
    }
    cur.norm2 = std::sqrt(n2);
    cur.rp_inf = rp;
    cur.rd_inf = rd;
    cur_exact = false;
    if (!best_is_cur && cur.norm2 < best.norm2) best_is_cur = true;
  }
  if (best_is_cur) copy_point(cur, best, false);
  info.iterations = it;
  // Barrier estimates of the bound multipliers: lam = kappa / slack.
  auto barrier_lam = [kappa](VectorXd& ll, VectorXd& lu, const VectorXd& z, const VectorXd& lb,
                             const VectorXd& ub) {
    for (Index i = 0; i < z.size(); ++i) {
      ll[i] = std::isfinite(lb[i]) ? kappa / (z[i] - lb[i]) : 0.0;
      lu[i] = std::isfinite(ub[i]) ? kappa / (ub[i] - z[i]) : 0.0;
    }
  };
  for (std::size_t k = 0; k < N; ++k) barrier_lam(best.llu[k], best.luu[k], best.u[k], lbu[k], ubu[k]);
  for (std::size_t k = 1; k <= N; ++k) barrier_lam(best.llx[k], best.lux[k], best.x[k], lbx[k], ubx[k]);
  // The returned residuals are evaluated (the bound multipliers do not enter the barrier residual).
  evaluate(best, kappa);
  const Kkt kkt = unscaled_kkt(best, true);
  report(info, kkt);
  // Without bounds the barrier problem is the QP itself, and a converged iterate may meet the accurate
  // criteria; with bounds its gap m kappa keeps it Approximate.
  if (info.status == SolverStatus::Approximate && kkt.met(settings.tolerance))
    info.status = SolverStatus::Solved;
  info.best_iterate_returned = info.status == SolverStatus::NumericalFailure;
  return info;
}

// ------------------------------------------------------------------------------------------------
// Accurate mode: Mehrotra predictor-corrector primal-dual interior point, iterates inside the box.
//
// As in real-time mode, the residuals of a new iterate are predicted, not evaluated: the Newton steps solve
// the LQ problem with the gradient h = g + C'pi (the stationarity residual without the bound multipliers), so
// they return dpi, and the linearised stationarity and dynamics then hold along the step,
//   rd(a) = (1 - a) rd - a Delta du,   e(a) = (1 - a) e
// (Delta: regularisation of the factorisation, if any); only the complementarity is evaluated element-wise.
// Convergence is only reported on evaluated residuals.
FmpcInfo FmpcSolver::Workspace::solve_accurate() {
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
    // Complementarity Hessian: lam / slack.
    auto sigma = [](VectorXd& h, const VectorXd& z, const VectorXd& lb, const VectorXd& ub,
                    const VectorXd& ll, const VectorXd& lu) {
      for (Index i = 0; i < z.size(); ++i) {
        double hi = 0.0;
        if (std::isfinite(lb[i])) hi += ll[i] / (z[i] - lb[i]);
        if (std::isfinite(ub[i])) hi += lu[i] / (ub[i] - z[i]);
        h[i] = hi;
      }
    };
    for (std::size_t k = 0; k < N; ++k) sigma(su[k], cur.u[k], lbu[k], ubu[k], cur.llu[k], cur.luu[k]);
    // Blocks of states without bounds (x_bounded false) have no slacks and zero bound multipliers: the
    // element-wise passes below skip them.
    for (std::size_t k = 1; k <= N; ++k) {
      if (x_bounded[k])
        sigma(sx[k], cur.x[k], lbx[k], ubx[k], cur.llx[k], cur.lux[k]);
      else
        sx[k].setZero();
    }
    ++info.factorizations;
    if (!factor_newton()) {
      info.status = SolverStatus::NumericalFailure;
      info.detail = "Riccati factorisation failed (reduced Hessian not positive definite)";
      break;
    }
    // Predictor (affine scaling): LQ gradient h = g + C'pi = rd + lam_l - lam_u (the step returns dpi).
    for (std::size_t k = 0; k < N; ++k) gu[k] = cur.ru[k] + cur.llu[k] - cur.luu[k];
    for (std::size_t k = 1; k <= N; ++k) gx[k] = cur.rx[k] + cur.llx[k] - cur.lux[k];
    solve_newton(gx, gu, cur.e, dxa, dua, pin);
    // Step lengths of the affine direction; dlam_l = -lam_l - lam_l/s_l dz, dlam_u = -lam_u + lam_u/s_u dz.
    double alpha = 1.0;
    auto affine_steps = [&](const VectorXd& z, const VectorXd& dz, const VectorXd& lb, const VectorXd& ub,
                            const VectorXd& ll, const VectorXd& lu) {
      alpha = max_step(z, dz, lb, ub, alpha);
      for (Index i = 0; i < z.size(); ++i) {
        if (std::isfinite(lb[i])) {
          const double d = -ll[i] - ll[i] / (z[i] - lb[i]) * dz[i];
          if (d < 0) alpha = std::min(alpha, -ll[i] / d);
        }
        if (std::isfinite(ub[i])) {
          const double d = -lu[i] + lu[i] / (ub[i] - z[i]) * dz[i];
          if (d < 0) alpha = std::min(alpha, -lu[i] / d);
        }
      }
    };
    for (std::size_t k = 0; k < N; ++k)
      affine_steps(cur.u[k], dua[k], lbu[k], ubu[k], cur.llu[k], cur.luu[k]);
    for (std::size_t k = 1; k <= N; ++k)
      if (x_bounded[k]) affine_steps(cur.x[k], dxa[k], lbx[k], ubx[k], cur.llx[k], cur.lux[k]);
    double mu_aff = 0.0;
    auto affine_mu = [&](const VectorXd& z, const VectorXd& dz, const VectorXd& lb, const VectorXd& ub,
                         const VectorXd& ll, const VectorXd& lu) {
      for (Index i = 0; i < z.size(); ++i) {
        if (std::isfinite(lb[i])) {
          const double s = z[i] - lb[i];
          const double d = -ll[i] - ll[i] / s * dz[i];
          mu_aff += (s + alpha * dz[i]) * (ll[i] + alpha * d);
        }
        if (std::isfinite(ub[i])) {
          const double s = ub[i] - z[i];
          const double d = -lu[i] + lu[i] / s * dz[i];
          mu_aff += (s - alpha * dz[i]) * (lu[i] + alpha * d);
        }
      }
    };
    for (std::size_t k = 0; k < N; ++k) affine_mu(cur.u[k], dua[k], lbu[k], ubu[k], cur.llu[k], cur.luu[k]);
    for (std::size_t k = 1; k <= N; ++k)
      if (x_bounded[k]) affine_mu(cur.x[k], dxa[k], lbx[k], ubx[k], cur.llx[k], cur.lux[k]);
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
    // Corrector: complementarity targets c = target - ds_aff dlam_aff; LQ gradient h - c_l/s_l + c_u/s_u.
    auto corrector_gradient = [&](VectorXd& g, const VectorXd& z, const VectorXd& dz, const VectorXd& lb,
                                  const VectorXd& ub, const VectorXd& ll, const VectorXd& lu) {
      for (Index i = 0; i < z.size(); ++i) {
        if (std::isfinite(lb[i])) {
          const double s = z[i] - lb[i];
          const double d = -ll[i] - ll[i] / s * dz[i];
          g[i] -= (target - dz[i] * d) / s;
        }
        if (std::isfinite(ub[i])) {
          const double s = ub[i] - z[i];
          const double d = -lu[i] + lu[i] / s * dz[i];
          g[i] += (target + dz[i] * d) / s;
        }
      }
    };
    for (std::size_t k = 0; k < N; ++k)
      corrector_gradient(gu[k], cur.u[k], dua[k], lbu[k], ubu[k], cur.llu[k], cur.luu[k]);
    for (std::size_t k = 1; k <= N; ++k)
      if (x_bounded[k]) corrector_gradient(gx[k], cur.x[k], dxa[k], lbx[k], ubx[k], cur.llx[k], cur.lux[k]);
    solve_newton(gx, gu, cur.e, dx, du, pin);
    if (!step_finite()) {
      info.status = SolverStatus::NumericalFailure;
      info.detail = "Newton step not finite";
      break;
    }
    // Full step: dlam_l = c_l/s_l - lam_l - lam_l/s_l dz, dlam_u = c_u/s_u - lam_u + lam_u/s_u dz.
    // The multiplier steps are formed in trial.ll*/lu* (as directions), then the step length is found.
    auto dual_direction = [&](VectorXd& dll, VectorXd& dlu, const VectorXd& z, const VectorXd& dz,
                              const VectorXd& dza, const VectorXd& lb, const VectorXd& ub, const VectorXd& ll,
                              const VectorXd& lu) {
      for (Index i = 0; i < z.size(); ++i) {
        dll[i] = 0.0;
        dlu[i] = 0.0;
        if (std::isfinite(lb[i])) {
          const double s = z[i] - lb[i];
          const double da = -ll[i] - ll[i] / s * dza[i];
          const double c = target - dza[i] * da;
          dll[i] = c / s - ll[i] - ll[i] / s * dz[i];
        }
        if (std::isfinite(ub[i])) {
          const double s = ub[i] - z[i];
          const double da = -lu[i] + lu[i] / s * dza[i];
          const double c = target + dza[i] * da;
          dlu[i] = c / s - lu[i] + lu[i] / s * dz[i];
        }
      }
    };
    double amax = 1e30;  // the step may be a full Newton step when the bounds allow it
    for (std::size_t k = 0; k < N; ++k) {
      dual_direction(trial.llu[k], trial.luu[k], cur.u[k], du[k], dua[k], lbu[k], ubu[k], cur.llu[k],
                     cur.luu[k]);
      amax = max_step(cur.u[k], du[k], lbu[k], ubu[k], amax);
      amax = max_dual_step(cur.llu[k], trial.llu[k], amax);
      amax = max_dual_step(cur.luu[k], trial.luu[k], amax);
    }
    for (std::size_t k = 1; k <= N; ++k) {
      if (!x_bounded[k]) {
        trial.llx[k].setZero();
        trial.lux[k].setZero();
        continue;
      }
      dual_direction(trial.llx[k], trial.lux[k], cur.x[k], dx[k], dxa[k], lbx[k], ubx[k], cur.llx[k],
                     cur.lux[k]);
      amax = max_step(cur.x[k], dx[k], lbx[k], ubx[k], amax);
      amax = max_dual_step(cur.llx[k], trial.llx[k], amax);
      amax = max_dual_step(cur.lux[k], trial.lux[k], amax);
    }
    const double a = std::min(1.0, std::max(tau, 1.0 - cur.mu) * amax);
    double rd = 0.0, rp = 0.0;
    trial.x[0] = cur.x[0];
    for (std::size_t k = 0; k < N; ++k) {
      trial.u[k] = cur.u[k] + a * du[k];
      trial.pi[k] = cur.pi[k] + a * pin[k];
      trial.llu[k] = cur.llu[k] + a * trial.llu[k];
      trial.luu[k] = cur.luu[k] + a * trial.luu[k];
      const double shift = input_shift(k);
      trial.ru[k] = (1.0 - a) * cur.ru[k] - (a * shift) * du[k];
      trial.e[k] = (1.0 - a) * cur.e[k];
      rd = std::max(rd, trial.ru[k].lpNorm<Eigen::Infinity>());
      rp = std::max(rp, trial.e[k].lpNorm<Eigen::Infinity>());
    }
    for (std::size_t k = 1; k <= N; ++k) {
      trial.x[k] = cur.x[k] + a * dx[k];
      trial.llx[k] = cur.llx[k] + a * trial.llx[k];
      trial.lux[k] = cur.lux[k] + a * trial.lux[k];
      trial.rx[k] = (1.0 - a) * cur.rx[k];
      rd = std::max(rd, trial.rx[k].lpNorm<Eigen::Infinity>());
    }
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

// The KKT conditions in the caller's units at an evaluated iterate (evaluate(), and in accurate mode
// add_bound_multipliers(), of `it`; barrier: real-time mode, whose gradient carries the barrier's and whose
// bound multipliers are kappa / slack). A scaled variable zs = z / d has the scaled residual cost * d * r, so
// the caller's stationarity residual is rs / (cost d) and the dynamics defect d * es.
FmpcSolver::Workspace::Kkt FmpcSolver::Workspace::unscaled_kkt(const Iterate& it, bool barrier) {
  Kkt kkt;
  double x_size = dxs.cwiseProduct(it.x[0]).lpNorm<Eigen::Infinity>(), b_size = 0.0;
  for (std::size_t k = 0; k < N; ++k) {
    kkt.primal = std::max(kkt.primal, it.e[k].cwiseAbs().cwiseProduct(dxs).maxCoeff());
    x_size = std::max(x_size, it.x[k + 1].cwiseAbs().cwiseProduct(dxs).maxCoeff());
    b_size = std::max(b_size, b[k].cwiseAbs().cwiseProduct(dxs).maxCoeff());
  }
  // Stationarity r = g + C'pi + (bound terms), g = H z + q the objective's own gradient. Its size is that of
  // the largest of its terms (H z, q, the multiplier terms B'pi, A'pi, pi and the bound multipliers), as OSQP
  // measures it: a residual at the rounding of its terms is then small, whatever cancels in their sum.
  double term_size = 0.0, zg = 0.0;
  auto stationarity = [&](const VectorXd& z, const VectorXd& res, const VectorXd& grad, const VectorXd& lin,
                          const VectorXd& bound_term, const VectorXd* previous_pi, const VectorXd& d) {
    for (Index i = 0; i < z.size(); ++i) {
      const double to_caller = 1.0 / (cost * d[i]);
      // r = g + (B'pi or A'pi - pi_prev) + bound term: the dynamics term is what is left.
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
                         const VectorXd& ll, const VectorXd& lu) {
    if (barrier) {
      bound_term = bar;
      grad = evaluated - bar;
    } else {
      bound_term = lu - ll;
      grad = evaluated;
    }
  };
  for (std::size_t k = 0; k < N; ++k) {
    split(bound_scratch_u, grad_scratch_u, it.gu[k], bu[k], it.llu[k], it.luu[k]);
    stationarity(it.u[k], it.ru[k], grad_scratch_u, r[k], bound_scratch_u, nullptr, dus);
  }
  for (std::size_t k = 1; k <= N; ++k) {
    split(bound_scratch_x, grad_scratch_x, it.gx[k], bx[k], it.llx[k], it.lux[k]);
    stationarity(it.x[k], it.rx[k], grad_scratch_x, q[k], bound_scratch_x, &it.pi[k - 1], dxs);
  }
  kkt.gap = static_cast<double>(n_bounds) * complementarity(it) / cost;
  const double f = scaled_objective(it) / cost;
  auto relative = [](double v, double of) { return v == 0.0 ? 0.0 : v / std::max(of, 1e-300); };
  kkt.rel_primal = relative(kkt.primal, std::max(x_size, b_size));
  kkt.rel_dual = relative(kkt.dual, term_size);
  kkt.rel_gap = relative(kkt.gap, std::max(std::abs(f), std::abs(zg / cost)));
  return kkt;
}

// Farkas: with multipliers y = (pi, lam_l, lam_u >= 0) of the (scaled) constraints C z + c = 0, lb <= z <=
// ub, every feasible z has 0 >= D + z'(C'pi - lam_l + lam_u), D = pi'c + lam_l'lb - lam_u'ub. So D > ||z||_1
// *
// ||C'pi - lam_l + lam_u||_inf rules out every feasible z of that size; an interior-point method on an
// infeasible problem drives y there (its multipliers grow without bound while C'pi - lam stays near -g). The
// size allowed is 1e6 times the data's (scaled, of order one), so only a problem whose every solution would
// be a million times larger than its data is called infeasible. `it` is evaluated (with its multipliers).
bool FmpcSolver::Workspace::primal_infeasibility_certificate(const Iterate& it) {
  double D = 0.0, H = 0.0, size = x0.lpNorm<Eigen::Infinity>();
  Index n = 0;
  auto bounds = [&](const VectorXd& lb, const VectorXd& ub, const VectorXd& ll, const VectorXd& lu,
                    const VectorXd& res, const VectorXd& grad) {
    for (Index i = 0; i < lb.size(); ++i) {
      if (std::isfinite(lb[i])) D += ll[i] * lb[i], size = std::max(size, std::abs(lb[i]));
      if (std::isfinite(ub[i])) D -= lu[i] * ub[i], size = std::max(size, std::abs(ub[i]));
      H = std::max(H, std::abs(res[i] - grad[i]));
    }
    n += lb.size();
  };
  for (std::size_t k = 0; k < N; ++k) {
    // c_k: b_k, and A_0 x_0 for the first stage (x_0 is fixed).
    D += it.pi[k].dot(b[k]);
    size = std::max(size, b[k].lpNorm<Eigen::Infinity>());
    bounds(lbu[k], ubu[k], it.llu[k], it.luu[k], it.ru[k], it.gu[k]);
    bounds(lbx[k + 1], ubx[k + 1], it.llx[k + 1], it.lux[k + 1], it.rx[k + 1], it.gx[k + 1]);
  }
  ax0.setZero();
  detail::gemv<detail::Op::Add>(ax0.data(), dims.nx, pd.A[0].data(), pd.nxp, it.x[0].data(), dims.nx);
  D += it.pi[0].dot(ax0);
  const double z_max = 1e6 * std::max(1.0, size);
  return D > 0 && D > static_cast<double>(n) * z_max * H;
}

void FmpcSolver::Workspace::report(FmpcInfo& info, const Kkt& kkt) const {
  info.primal_residual = kkt.primal;
  info.dual_residual = kkt.dual;
  info.duality_gap = kkt.gap;
  info.relative_primal_residual = kkt.rel_primal;
  info.relative_dual_residual = kkt.rel_dual;
  info.relative_duality_gap = kkt.rel_gap;
}

void FmpcSolver::Workspace::write_solution(const Iterate& it, bool /*barrier_duals*/) {
  const double inv_cost = 1.0 / cost;
  for (std::size_t k = 0; k <= N; ++k) {
    solution.x[k] = dxs.cwiseProduct(it.x[k]);
    if (k >= 1) {
      solution.lam_lbx[k] = inv_cost * it.llx[k].cwiseQuotient(dxs);
      solution.lam_ubx[k] = inv_cost * it.lux[k].cwiseQuotient(dxs);
    } else {
      solution.lam_lbx[0].setZero();
      solution.lam_ubx[0].setZero();
    }
    if (k < N) {
      solution.u[k] = dus.cwiseProduct(it.u[k]);
      solution.pi[k] = inv_cost * it.pi[k].cwiseQuotient(dxs);
      solution.lam_lbu[k] = inv_cost * it.llu[k].cwiseQuotient(dus);
      solution.lam_ubu[k] = inv_cost * it.luu[k].cwiseQuotient(dus);
    }
  }
  solution.has_duals = true;
}

// ------------------------------------------------------------------------------------------------
FmpcSolver::FmpcSolver(const QpDimensions& dims, const FmpcSettings& settings) {
  if (!dims.valid()) throw std::invalid_argument("FmpcSolver: dimensions must satisfy N, nx, nu >= 1");
  validate_settings(settings);
  w_ = std::make_unique<Workspace>(dims, settings);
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
  info.status = SolverStatus::Solved;
  if (!w_->check_data(problem, info)) return info;
  w_->scale_data(problem);
  w_->check_convexity(info);
  return info;
}

FmpcInfo validate(const OcpQp& problem, bool check_convexity) {
  FmpcInfo info;
  if (!problem.dims.valid()) {
    info.status = SolverStatus::InvalidDimensions;
    info.detail = "N, nx, nu must be >= 1";
    return info;
  }
  FmpcSettings settings;
  settings.check_convexity = check_convexity;
  FmpcSolver solver(problem.dims, settings);
  return solver.check(problem);
}

FmpcInfo FmpcSolver::solve(const OcpQp& problem) noexcept {
  return solve_impl(problem, nullptr);
}

FmpcInfo FmpcSolver::solve(const OcpQp& problem, const OcpQpSolution& warm_start) noexcept {
  return solve_impl(problem, &warm_start);
}

FmpcInfo FmpcSolver::solve_impl(const OcpQp& problem, const OcpQpSolution* warm) noexcept {
  SEMIACTIVE_NO_MALLOC_SCOPE;
  const auto start = std::chrono::steady_clock::now();
  Workspace& w = *w_;
  FmpcInfo info;
  auto finish = [&start](FmpcInfo& i) {
    i.solve_time_us =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
    return i;
  };
  if (!w.check_data(problem, info)) return finish(info);
  if (warm) {
    if (!warm->has_sizes(w.dims)) {
      info.status = SolverStatus::InvalidDimensions;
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
    if (!ok) {
      info.status = SolverStatus::InvalidData;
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
  FmpcInfo result = w.settings.mode == FmpcMode::RealTime ? w.solve_realtime() : w.solve_accurate();
  w.write_solution(w.best, w.settings.mode == FmpcMode::RealTime);
  result.objective = w.scaled_objective(w.best) / w.cost;  // both modes end with evaluate(best)
  result.max_bound_violation = max_bound_violation(problem, w.solution);
  if (!std::isfinite(result.objective)) {
    result.status = SolverStatus::NumericalFailure;
    result.objective = 0.0;
  }
  return finish(result);
}

}  // namespace semiactive::solver
