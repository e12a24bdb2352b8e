// The Newton step of the FMPC solver: the LQ problem of the barrier (or complementarity) Hessian, solved by
// the stage-wise Riccati recursion or by partial condensing, with the general rows' slacks eliminated.
//
// With slacks t = C z (z = [x; u] of a stage, C = [Cs Ds]), the step's equations for a stage's rows are
//   Sigma_t dt - dy = -h_t,   C dz - dt = -e_g,
// so dt = C dz + e_g and dy = Sigma_t dt + h_t, and what is left is the LQ problem of the states and inputs
// with the stage Hessian plus C'Sigma_t C and the gradient plus C'(Sigma_t e_g + h_t).
#include "fmpc_workspace.hpp"

namespace semiactive::solver::detail {
namespace {

/// out(0:m, 0:n) = M1' diag(s) M2 for the rows' matrices M1 (r x m), M2 (r x n); out may be padded (more
/// rows than m, left as they are).
void weighted_product(const MatrixXd& M1, const VectorXd& s, const MatrixXd& M2, MatrixXd& out) {
  for (Index j = 0; j < M2.cols(); ++j)
    for (Index i = 0; i < M1.cols(); ++i) {
      double v = 0.0;
      for (Index l = 0; l < M1.rows(); ++l) v += M1(l, i) * s[l] * M2(l, j);
      out(i, j) = v;
    }
}

}  // namespace

// Partial condensing when the settings ask for it, it saves flops at these sizes, no eliminated state has a
// bound (their barrier Hessian would change the pairs' Hessians at every step) and no stage has general
// rows (their C'Sigma C likewise): otherwise the stage-wise recursion, which takes everything.
void FmpcWorkspace::choose_newton_step() {
  use_pairs =
      settings.partial_condensing && !has_general && detail::PairedRiccati::pays_off(dims.nx, dims.nu);
  for (std::size_t k = 1; k < N && use_pairs; ++k)
    if (x_bounded[k] && detail::PairedRiccati::eliminated(static_cast<Index>(k), dims.N)) use_pairs = false;
  if (use_pairs && !pairs_current) {
    paired.pair_stages(pd);
    pairs_current = true;
  }
}

// Factorise for the Hessian diagonal (sx, su, and the slacks' st through C'st C), regularising the reduced
// input Hessians only if they are not numerically positive definite.
bool FmpcWorkspace::factor_newton() {
  if (has_general) {
    for (std::size_t k = 0; k <= N; ++k) {
      const MatrixXd& C = Cs[k];
      const VectorXd& s = st[k];
      general_terms.active[k] = C.rows() > 0;
      if (C.rows() == 0) continue;
      // Q += C' diag(s) C, St += C' diag(s) D, R += D' diag(s) D (x_0 is fixed: stage 0 needs R only).
      if (k > 0) weighted_product(C, s, C, general_terms.Q[k]);
      if (k == N) break;
      weighted_product(Ds[k], s, Ds[k], general_terms.R[k]);
      if (k > 0) weighted_product(C, s, Ds[k], general_terms.St[k]);
    }
  }
  for (const double regularisation : {0.0, 1e-12, 1e-8}) {
    const bool ok = use_pairs
                        ? paired.factor(sx, su, regularisation)
                        : riccati.factor(pd, sx, su, regularisation, has_general ? &general_terms : nullptr);
    if (ok) return true;
  }
  return false;
}

void FmpcWorkspace::solve_newton(const Vectors& gradient_x, const Vectors& gradient_u,
                                 const Vectors& gradient_t, const Vectors& defects,
                                 const Vectors& row_defects, Vectors& step_x, Vectors& step_u,
                                 Vectors& step_t, Vectors& step_pi, Vectors& step_y) {
  if (use_pairs) {
    paired.solve(pd, gradient_x, gradient_u, defects, step_x, step_u, step_pi);
    return;
  }
  if (!has_general) {
    riccati.solve(pd, gradient_x, gradient_u, defects, step_x, step_u, step_pi);
    return;
  }
  // The gradient with the rows' terms C'(Sigma_t e_g + h_t), then the slacks' and multipliers' steps.
  for (std::size_t k = 0; k <= N; ++k) {
    row_scratch[k] = st[k].cwiseProduct(row_defects[k]) + gradient_t[k];
    if (k > 0) {
      hx_rows[k] = gradient_x[k];
      add_transposed_product(hx_rows[k], Cs[k], row_scratch[k]);
    }
    if (k < N) {
      hu_rows[k] = gradient_u[k];
      add_transposed_product(hu_rows[k], Ds[k], row_scratch[k]);
    }
  }
  riccati.solve(pd, hx_rows, hu_rows, defects, step_x, step_u, step_pi);
  for (std::size_t k = 0; k <= N; ++k) {
    if (step_t[k].size() == 0) continue;
    step_t[k] = row_defects[k];
    add_product(step_t[k], Cs[k], step_x[k]);
    if (k < N) add_product(step_t[k], Ds[k], step_u[k]);
    step_y[k] = st[k].cwiseProduct(step_t[k]) + gradient_t[k];
  }
}

bool FmpcWorkspace::step_finite() const {
  for (std::size_t k = 0; k < N; ++k)
    if (!finite(du[k]) || !finite(dx[k + 1]) || !finite(dpi[k])) return false;
  if (has_general)
    for (std::size_t k = 0; k <= N; ++k)
      if (!finite(dt[k]) || !finite(dy[k])) return false;
  return true;
}

}  // namespace semiactive::solver::detail
