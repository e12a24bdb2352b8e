// Problem data of the FMPC solver: validation, scaling (Ruiz equilibration of the stage blocks, row scales of
// the general rows), the convexity check.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "fmpc_workspace.hpp"

namespace semiactive::solver::detail {
namespace {

bool no_nan(const VectorXd& v) {
  for (Index i = 0; i < v.size(); ++i)
    if (std::isnan(v[i])) return false;
  return true;
}

template <typename M>
bool same_bits(const M& a, const M& b) {
  return a.size() == b.size() &&
         std::memcmp(a.data(), b.data(), static_cast<std::size_t>(a.size()) * sizeof(double)) == 0;
}

}  // namespace

bool FmpcWorkspace::check_data(const OcpQp& p, FmpcInfo& info) {
  auto fail = [&info](SolverStatus s, const char* what, std::size_t k) {
    info.status = s;
    info.detail = what;
    info.stage = static_cast<Index>(k);
    return false;
  };
  if (!(p.dims == dims) || !p.has_consistent_sizes())
    return fail(SolverStatus::invalid_dimensions, "problem sizes differ from the solver's dimensions", 0) ||
           (info.stage = -1, false);
  if (!finite(p.x0)) return fail(SolverStatus::invalid_data, "x0: NaN or Inf", 0) || (info.stage = -1, false);
  // A lower and an upper bound list: no NaN, an interior, and no +inf lower or -inf upper side.
  auto bounds = [&](const VectorXd& lo, const VectorXd& hi, const char* nan, const char* infinite,
                    const char* empty, std::size_t k) {
    if (!no_nan(lo) || !no_nan(hi)) return fail(SolverStatus::invalid_data, nan, k);
    for (Index i = 0; i < lo.size(); ++i) {
      if (lo[i] == kInfinity || hi[i] == -kInfinity)
        return fail(SolverStatus::empty_bound_interval, infinite, k);
      if (!(lo[i] < hi[i])) return fail(SolverStatus::empty_bound_interval, empty, k);
    }
    return true;
  };
  // Matrices the caller did not change were checked when they were given.
  for (std::size_t k = 0; k <= N; ++k) {
    if (changed.Q && !finite(p.Q[k])) return fail(SolverStatus::invalid_data, "Q: NaN or Inf", k);
    if (!finite(p.q[k])) return fail(SolverStatus::invalid_data, "q: NaN or Inf", k);
    if (changed.C && !finite(p.C[k])) return fail(SolverStatus::invalid_data, "C: NaN or Inf", k);
    if (!bounds(p.lg[k], p.ug[k], "lg/ug: NaN", "lg = +inf or ug = -inf", "lg >= ug", k)) return false;
    if (k < N) {
      if (changed.A && !finite(p.A[k])) return fail(SolverStatus::invalid_data, "A: NaN or Inf", k);
      if (changed.B && !finite(p.B[k])) return fail(SolverStatus::invalid_data, "B: NaN or Inf", k);
      if (!finite(p.b[k])) return fail(SolverStatus::invalid_data, "b: NaN or Inf", k);
      if (changed.S && !finite(p.S[k])) return fail(SolverStatus::invalid_data, "S: NaN or Inf", k);
      if (changed.R && !finite(p.R[k])) return fail(SolverStatus::invalid_data, "R: NaN or Inf", k);
      if (changed.D && !finite(p.D[k])) return fail(SolverStatus::invalid_data, "D: NaN or Inf", k);
      if (!finite(p.r[k])) return fail(SolverStatus::invalid_data, "r: NaN or Inf", k);
      if (!bounds(p.lbu[k], p.ubu[k], "lbu/ubu: NaN", "lbu = +inf or ubu = -inf", "lbu >= ubu", k))
        return false;
    }
    if (k >= 1 && !bounds(p.lbx[k], p.ubx[k], "lbx/ubx: NaN", "lbx = +inf or ubx = -inf", "lbx >= ubx", k))
      return false;
  }
  return true;
}

bool FmpcWorkspace::check_convexity(FmpcInfo& info) {
  auto fail = [&info](const char* what, std::size_t k) {
    info.status = SolverStatus::non_convex;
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

void FmpcWorkspace::scale_data(const OcpQp& p) {
  update_scaling(p);
  // A matrix is rewritten only when the caller changed it or the scaling changed (in closed loop x0 and
  // some of A, B change; the weights and usually the scaling do not).
  const bool same_scale =
      scaled_valid && x_scale == written_x_scale && u_scale == written_u_scale && cost == written_cost;
  scale_stage_matrices(p, same_scale);
  if (has_general && (changed.C || changed.D || !same_scale)) scale_general_rows(p);
  scale_vectors(p);
  written_x_scale = x_scale;
  written_u_scale = u_scale;
  written_cost = cost;
  scaled_valid = true;
  find_bounded_blocks();
}

void FmpcWorkspace::update_scaling(const OcpQp& p) {
  // The scales depend on the matrices (and the bounds) only: recomputed when one of them or the setting
  // changed.
  const bool stage_matrices_changed = changed.Q || changed.A || changed.B || changed.S || changed.R;
  const bool bounds_rescaled = settings.scale && equilibration.update_bound_scales(p);
  if (!scaled_valid || stage_matrices_changed || bounds_rescaled || settings.scale != scaled_with_scaling) {
    if (settings.scale)
      equilibration.compute(p);
    else
      equilibration.set_identity();
    scaled_with_scaling = settings.scale;
  }
  x_scale = equilibration.state_scale();
  u_scale = equilibration.input_scale();
  cost = equilibration.cost_scale();
  x_scale_inv = x_scale.cwiseInverse();
}

void FmpcWorkspace::scale_stage_matrices(const OcpQp& p, bool same_scale) {
  const Index nx = dims.nx, nu = dims.nu;
  // Scaled data, written straight into the padded blocks (and their transposes); Hessian blocks symmetrised.
  // A stage with the same matrix as the one before shares its block (a time-invariant model is stored once).
  auto rewrite = [this, same_scale](const Matrices& source, bool source_changed, detail::StageBlocks& blocks,
                                    detail::StageBlocks* transposes, auto write) {
    if (!source_changed && same_scale) return;
    pairs_current = false;
    for (std::size_t k = 0; k < source.size(); ++k) {
      if (k > 0 && same_bits(source[k], source[k - 1])) {
        blocks.share_previous(k);
        if (transposes) transposes->share_previous(k);
        continue;
      }
      write(source[k], blocks.own(k), transposes ? &transposes->own(k) : nullptr);
    }
  };
  hessians_rewritten = hessians_rewritten || changed.Q || changed.S || changed.R || !same_scale;
  rewrite(p.Q, changed.Q, pd.Q, nullptr, [&](const MatrixXd& pQ, MatrixXd& sQ, MatrixXd*) {
    for (Index j = 0; j < nx; ++j)
      for (Index i = 0; i < nx; ++i)
        sQ(i, j) =
            cost * x_scale[i] * x_scale[j] * (0.5 * pQ(i, j) + 0.5 * pQ(j, i));  // no overflow at 1e308
  });
  rewrite(p.A, changed.A, pd.A, &pd.At, [&](const MatrixXd& pA, MatrixXd& sA, MatrixXd* sAt) {
    for (Index j = 0; j < nx; ++j)
      for (Index i = 0; i < nx; ++i) (*sAt)(j, i) = sA(i, j) = x_scale_inv[i] * pA(i, j) * x_scale[j];
  });
  rewrite(p.B, changed.B, pd.B, &pd.Bt, [&](const MatrixXd& pB, MatrixXd& sB, MatrixXd* sBt) {
    for (Index j = 0; j < nu; ++j)
      for (Index i = 0; i < nx; ++i) (*sBt)(j, i) = sB(i, j) = x_scale_inv[i] * pB(i, j) * u_scale[j];
  });
  rewrite(p.S, changed.S, pd.S, &pd.St, [&](const MatrixXd& pS, MatrixXd& sS, MatrixXd* sSt) {
    for (Index j = 0; j < nx; ++j)
      for (Index i = 0; i < nu; ++i) (*sSt)(j, i) = sS(i, j) = cost * u_scale[i] * pS(i, j) * x_scale[j];
  });
  rewrite(p.R, changed.R, pd.R, nullptr, [&](const MatrixXd& pR, MatrixXd& sR, MatrixXd*) {
    for (Index j = 0; j < nu; ++j)
      for (Index i = 0; i < nu; ++i)
        sR(i, j) = cost * u_scale[i] * u_scale[j] * (0.5 * pR(i, j) + 0.5 * pR(j, i));
  });
}

void FmpcWorkspace::scale_general_rows(const OcpQp& p) {
  const Index nx = dims.nx, nu = dims.nu;
  // Each row of [C diag(x_scale), D diag(u_scale)] divided by its largest magnitude (a row of zeros, or of
  // rounding-level entries only, keeps the scale one), so that its slack is of the order of the scaled
  // variables.
  for (std::size_t k = 0; k <= N; ++k) {
    for (Index i = 0; i < p.C[k].rows(); ++i) {
      double m = 0.0;
      for (Index j = 0; j < nx; ++j) m = std::max(m, std::abs(p.C[k](i, j)) * x_scale[j]);
      if (k < N)
        for (Index j = 0; j < nu; ++j) m = std::max(m, std::abs(p.D[k](i, j)) * u_scale[j]);
      row_scale[k][i] = m > 1e-150 ? std::exp2(std::round(std::log2(m))) : 1.0;
      for (Index j = 0; j < nx; ++j) Cs[k](i, j) = p.C[k](i, j) * x_scale[j] / row_scale[k][i];
      if (k < N)
        for (Index j = 0; j < nu; ++j) Ds[k](i, j) = p.D[k](i, j) * u_scale[j] / row_scale[k][i];
    }
  }
}

void FmpcWorkspace::scale_vectors(const OcpQp& p) {
  for (std::size_t k = 0; k <= N; ++k) {
    q[k] = cost * x_scale.cwiseProduct(p.q[k]);
    lbx[k] = p.lbx[k].cwiseQuotient(x_scale);
    ubx[k] = p.ubx[k].cwiseQuotient(x_scale);
    if (has_general) {
      lg[k] = p.lg[k].cwiseQuotient(row_scale[k]);
      ug[k] = p.ug[k].cwiseQuotient(row_scale[k]);
    }
    if (k == N) break;
    b[k] = p.b[k].cwiseProduct(x_scale_inv);
    r[k] = cost * u_scale.cwiseProduct(p.r[k]);
    lbu[k] = p.lbu[k].cwiseQuotient(u_scale);
    ubu[k] = p.ubu[k].cwiseQuotient(u_scale);
  }
  x0 = p.x0.cwiseQuotient(x_scale);
}

void FmpcWorkspace::find_bounded_blocks() {
  const Index nx = dims.nx;
  n_bounds = 0;
  for (std::size_t k = 1; k <= N; ++k) {
    x_bounded[k] = false;
    for (Index i = 0; i < nx; ++i)
      if (std::isfinite(lbx[k][i]) || std::isfinite(ubx[k][i])) x_bounded[k] = true;
  }
  x_bounded[0] = false;
  // The passes over bounded blocks skip the others: their barrier terms stay zero.
  for (std::size_t k = 0; k <= N; ++k)
    if (!x_bounded[k]) {
      sx[k].setZero();
      bx[k].setZero();
    }
  for_each_bounded_block([&](Kind kind, std::size_t k) {
    for_each_finite_bound(lb(kind)[k], ub(kind)[k], [&](Index, Side) { ++n_bounds; });
  });
}

}  // namespace semiactive::solver::detail
