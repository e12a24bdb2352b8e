#pragma once
/// Internal: the state of an FmpcSolver between and during solves, and the pieces of its algorithm, in the
/// manner of HPIPM's ocp_qp_{dim,res,kkt,ipm}:
///   fmpc_problem_data.cpp  validation, scaling (Ruiz equilibration, general rows), convexity check
///   fmpc_residuals.cpp     objective, residuals, complementarity, the caller's KKT conditions, certificates
///   fmpc_newton_step.cpp   the Newton step (stage-wise Riccati or paired stages, general-row terms)
///   fmpc_line_search.cpp   steps to the boundary, the real-time line search on predicted residuals
///   fmpc_realtime.cpp      the real-time driver (Wang & Boyd)
///   fmpc_accurate.cpp      the accurate driver (Mehrotra predictor-corrector)
///   fmpc_solver.cpp        the public API, start points, the returned solution
///
/// Variables of the scaled problem: inputs u_k (k < N), states x_k (x_0 fixed), and a slack t_k = C_k x_k +
/// D_k u_k per general row (HPIPM's form: the row's bounds become a box on t_k, the equality C x + D u - t =
/// 0 has multipliers y_k). Boxes on u, x and t are handled alike, block by block (for_each_bounded_block),
/// bound by bound (for_each_finite_bound): each lower/upper x input/state/general case is written once.
#include <cmath>
#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "paired_riccati.hpp"
#include "riccati_recursion.hpp"
#include "ruiz_equilibration.hpp"
#include "semiactive/solver/fmpc_info.hpp"
#include "semiactive/solver/fmpc_settings.hpp"
#include "semiactive/solver/matrix_changes.hpp"
#include "semiactive/solver/ocp_qp.hpp"
#include "semiactive/solver/ocp_qp_solution.hpp"
#include "stage_hessian_check.hpp"

namespace semiactive::solver::detail {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;

inline Matrices matrices(std::size_t count, Index rows, Index cols) {
  return Matrices(count, MatrixXd::Zero(rows, cols));
}
inline Vectors vectors(std::size_t count, Index size) {
  return Vectors(count, VectorXd::Zero(size));
}
/// N+1 vectors of the general rows of each stage (ng, the terminal stage ng_terminal).
inline Vectors row_vectors(const QpDimensions& d) {
  Vectors v;
  v.reserve(static_cast<std::size_t>(d.N + 1));
  for (Index k = 0; k <= d.N; ++k) v.push_back(VectorXd::Zero(d.rows(k)));
  return v;
}

/// True when every entry is finite: x * 0 is 0 for finite x and NaN for NaN or Inf, so one vectorised sum
/// answers (cheaper than Eigen's allFinite, which is evaluated coefficient by coefficient).
template <typename Derived>
bool finite(const Eigen::DenseBase<Derived>& m) {
  return (m.derived().array() * 0.0).sum() == 0.0;
}

/// One side of a finite bound of a variable z: sign +1 for a lower bound (slack z - bound), -1 for an upper
/// one (slack bound - z). With it a formula is written once for both sides: slack = sign (z - bound), the
/// slack's step sign dz, the bound term of the stationarity -sign lam.
struct Side {
  double sign;
  double bound;
  bool lower;
  double slack(double z) const { return sign * (z - bound); }
};

/// Calls f(i, side) for each finite bound of a block with bounds lb, ub (lower before upper).
template <typename F>
inline void for_each_finite_bound(const VectorXd& lb, const VectorXd& ub, F&& f) {
  for (Index i = 0; i < lb.size(); ++i) {
    if (std::isfinite(lb[i])) f(i, Side{1.0, lb[i], true});
    if (std::isfinite(ub[i])) f(i, Side{-1.0, ub[i], false});
  }
}

/// Kinds of bounded variables: inputs u_k (k < N), states x_k (1 <= k <= N), general-row slacks t_k (k <= N).
enum class Kind { input, state, general };

/// Selects one of three members by kind.
template <typename T>
T& by_kind(Kind kind, T& input, T& state, T& general) {
  return kind == Kind::input ? input : (kind == Kind::state ? state : general);
}

/// A primal-dual point of the scaled problem and what is evaluated at it.
struct Iterate {
  explicit Iterate(const QpDimensions& d)
      : x(vectors(static_cast<std::size_t>(d.N) + 1, d.nx)),
        u(vectors(static_cast<std::size_t>(d.N), d.nu)),
        t(row_vectors(d)),
        pi(vectors(static_cast<std::size_t>(d.N), d.nx)),
        y(row_vectors(d)),
        lam_lbx(vectors(static_cast<std::size_t>(d.N) + 1, d.nx)),
        lam_ubx(vectors(static_cast<std::size_t>(d.N) + 1, d.nx)),
        lam_lbu(vectors(static_cast<std::size_t>(d.N), d.nu)),
        lam_ubu(vectors(static_cast<std::size_t>(d.N), d.nu)),
        lam_lg(row_vectors(d)),
        lam_ug(row_vectors(d)),
        gx(vectors(static_cast<std::size_t>(d.N) + 1, d.nx)),
        gu(vectors(static_cast<std::size_t>(d.N), d.nu)),
        rx(vectors(static_cast<std::size_t>(d.N) + 1, d.nx)),
        ru(vectors(static_cast<std::size_t>(d.N), d.nu)),
        rt(row_vectors(d)),
        e(vectors(static_cast<std::size_t>(d.N), d.nx)),
        eg(row_vectors(d)),
        general(d.ng > 0 || d.ng_terminal > 0) {}
  Vectors x, u, t;  // primal: states, inputs, general-row slacks
  Vectors pi, y;    // multipliers of the dynamics and of C x + D u - t = 0
  // Bound multipliers (accurate mode; real time: kappa / slack at the end).
  Vectors lam_lbx, lam_ubx, lam_lbu, lam_ubu, lam_lg, lam_ug;
  Vectors gx, gu;      // gradient of the objective (+ barrier in real-time mode)
  Vectors rx, ru, rt;  // stationarity residuals
  Vectors e;           // dynamics defects A x + B u + b - x+
  Vectors eg;          // general-row defects C x + D u - t
  bool general;        // has general rows (t, y, lam_lg, lam_ug, rt, eg not empty)
  double norm2 = 0.0;  // real time: ||(r, e)||_2
  double rd_inf = 0.0, rp_inf = 0.0, mu = 0.0;

  Vectors& z(Kind k) { return by_kind(k, u, x, t); }
  const Vectors& z(Kind k) const { return const_cast<Iterate*>(this)->z(k); }
  Vectors& lam_lower(Kind k) { return by_kind(k, lam_lbu, lam_lbx, lam_lg); }
  const Vectors& lam_lower(Kind k) const { return const_cast<Iterate*>(this)->lam_lower(k); }
  Vectors& lam_upper(Kind k) { return by_kind(k, lam_ubu, lam_ubx, lam_ug); }
  const Vectors& lam_upper(Kind k) const { return const_cast<Iterate*>(this)->lam_upper(k); }
  Vectors& r(Kind k) { return by_kind(k, ru, rx, rt); }
};

/// The multiplier of one side (lower or upper) of the bound of entry i of block (kind, k).
inline double& bound_multiplier(Iterate& it, Kind kind, std::size_t k, Index i, const Side& side) {
  return (side.lower ? it.lam_lower(kind) : it.lam_upper(kind))[k][i];
}

/// Copies the point (and its residual norms); the bound multipliers only if bound_duals (real-time mode has
/// none: they are formed from the barrier at the end).
void copy_point(const Iterate& from, Iterate& to, bool bound_duals = true);

/// The KKT conditions in the caller's units.
struct Kkt {
  double primal = 0.0, dual = 0.0, gap = 0.0;              // absolute, caller's units
  double rel_primal = 0.0, rel_dual = 0.0, rel_gap = 0.0;  // relative to the data's size
  bool met(double tol) const { return rel_primal <= tol && rel_dual <= tol && rel_gap <= tol; }
};

/// Accurate mode's stopping tolerances on the scaled residuals, tightened until the caller's KKT conditions
/// (tolerance tol, relative, caller's units) hold.
struct AccurateTolerances {
  double tol;                           // the caller's tolerance
  double rd = tol, rp = tol, mu = tol;  // on the scaled dual and primal residuals and complementarity
  int first_tightening = -1;            // iteration of the first tightening after the scaled ones were met
  /// Iterations allowed after the first tightening before the solve is stopped at its accuracy limit.
  static constexpr int kIterationsAfterTightening = 8;

  bool met(const Iterate& it) const { return it.rd_inf <= rd && it.rp_inf <= rp && it.mu <= mu; }
  /// Tightens each scaled tolerance whose condition `kkt` misses, by the ratio of the miss times margin.
  void tighten_to(const Iterate& it, const Kkt& kkt, double margin = 0.5);

 private:
  void tighten(double& scaled_tol, double scaled, double relative, double margin) const;
};

struct FmpcWorkspace {
  FmpcWorkspace(const QpDimensions& d, const FmpcSettings& s);

  QpDimensions dims;
  FmpcSettings settings;
  std::size_t N;
  // ---------------------------------------------------------------- scaled data (fmpc_problem_data.cpp)
  // x = x_scale .* xs, u = u_scale .* us, t = row_scale .* ts (per row and stage), objective multiplied by
  // cost. The stage matrices are in pd; the general rows in Cs, Ds (diag(row_scale)^-1 C diag(x_scale),
  // diag(row_scale)^-1 D diag(u_scale)).
  Vectors b, q, r, lbx, ubx, lbu, ubu, lg, ug;
  VectorXd x0;
  VectorXd x_scale, u_scale, x_scale_inv;
  Vectors row_scale;
  Matrices Cs, Ds;
  double cost = 1.0;
  Index n_bounds = 0;
  bool has_general = false;     // some stage has general rows
  std::vector<bool> x_bounded;  // x_k has some finite bound
  detail::PaddedStageData pd;   // A, B, Q, S, R as padded blocks, with transposes (the kernels' input)
  detail::StageHessianCheck hessian_check;
  detail::RuizEquilibration equilibration;
  bool scaled_valid = false;                  // a problem was scaled (the next one may reuse its blocks)
  bool scaled_with_scaling = true;            // settings.scale when the equilibration was last computed
  VectorXd written_x_scale, written_u_scale;  // the scaling the blocks of pd were last written with
  double written_cost = 0.0;
  MatrixChanges changed;           // of the problem being solved (all on the first solve)
  bool hessians_rewritten = true;  // since convexity was last established
  bool checked_valid = false, checked_full = false;
  // ---------------------------------------------------------------- iterates and steps
  Iterate cur, trial, best;
  Vectors sx, su, st;     // barrier / complementarity Hessian diagonal
  Vectors dx, du, dt;     // step
  Vectors dxa, dua, dta;  // affine step (accurate mode)
  Vectors dpi, dy;        // multiplier steps of the dynamics and of the general rows
  Vectors hx, hu, ht;     // LQ gradient h (accurate mode), the right-hand side of the Newton step
  Vectors bx, bu, bt;     // barrier gradient at the point last evaluated (real-time mode; with sx, su, st)
  // ---------------------------------------------------------------- the Newton step (fmpc_newton_step.cpp)
  detail::RiccatiRecursion riccati;
  // The Newton step by partial condensing (pairs of stages) when it pays off for (nx, nu) and the states it
  // eliminates have no bounds and no stage has general rows; pairs_current: its pair data are those
  // of the blocks in pd.
  detail::PairedRiccati paired;
  bool use_pairs = false, pairs_current = false;
  detail::StageHessianTerms general_terms;  // C'Sigma C, C'Sigma D, D'Sigma D of the general rows
  Vectors hx_rows, hu_rows, row_scratch;    // the LQ gradient with the general rows' terms
  // ---------------------------------------------------------------- scratch of the residuals
  VectorXd gx0;  // the objective gradient of x_0 (scaled_objective)
  VectorXd ax0;  // A_0 x_0 (primal_infeasibility_certificate)
  VectorXd bound_scratch_x, grad_scratch_x, bound_scratch_u, grad_scratch_u;  // unscaled_kkt
  OcpQpSolution solution;

  // Per-kind views of the workspace vectors.
  const Vectors& lb(Kind k) const { return by_kind(k, lbu, lbx, lg); }
  const Vectors& ub(Kind k) const { return by_kind(k, ubu, ubx, ug); }
  Vectors& sigma(Kind k) { return by_kind(k, su, sx, st); }
  Vectors& step(Kind k) { return by_kind(k, du, dx, dt); }
  Vectors& affine_step(Kind k) { return by_kind(k, dua, dxa, dta); }
  Vectors& lq_gradient(Kind k) { return by_kind(k, hu, hx, ht); }
  Vectors& barrier_gradient(Kind k) { return by_kind(k, bu, bx, bt); }
  /// The scale of entry i of a variable of kind k at stage s (caller's value = scale * scaled value).
  double scale(Kind k, std::size_t s, Index i) const {
    return k == Kind::input ? u_scale[i] : (k == Kind::state ? x_scale[i] : row_scale[s][i]);
  }
  /// What the last factorisation added to the diagonal of stage k's reduced input Hessian.
  double input_shift(std::size_t k) const {
    return use_pairs ? paired.input_shift(static_cast<Index>(k)) : riccati.input_shift(static_cast<Index>(k));
  }

  /// Calls f(kind, k) for every block that has bounds: the inputs of every stage, the bounded states, the
  /// general-row slacks of every stage with rows.
  template <typename F>
  void for_each_bounded_block(F&& f) const {
    for (std::size_t k = 0; k < N; ++k) f(Kind::input, k);
    for (std::size_t k = 1; k <= N; ++k)
      if (x_bounded[k]) f(Kind::state, k);
    if (has_general)
      for (std::size_t k = 0; k <= N; ++k)
        if (lg[k].size() > 0) f(Kind::general, k);
  }

  // ---------------------------------------------------------------- fmpc_problem_data.cpp
  bool check_data(const OcpQp& p, FmpcInfo& info);
  bool check_convexity(FmpcInfo& info);
  void scale_data(const OcpQp& p);
  void update_scaling(
      const OcpQp& p);  // x_scale, u_scale, cost (and x_scale_inv): recomputed when the data ask for it
  void scale_stage_matrices(const OcpQp& p, bool same_scale);  // pd's blocks
  void scale_general_rows(const OcpQp& p);                     // row_scale, Cs, Ds
  void scale_vectors(const OcpQp& p);                          // b, q, r, the bounds, x0
  void find_bounded_blocks();                                  // x_bounded, n_bounds
  // ---------------------------------------------------------------- fmpc_residuals.cpp
  void general_rows(Iterate& it) const;  // it.eg = Cs x + Ds u - t
  void evaluate(Iterate& it, double kappa);
  void add_bound_multipliers(Iterate& it);
  double complementarity(const Iterate& it) const;
  double scaled_objective(const Iterate& it);
  Kkt unscaled_kkt(const Iterate& it, bool barrier);
  bool primal_infeasibility_certificate(const Iterate& it);
  // ---------------------------------------------------------------- fmpc_newton_step.cpp
  void choose_newton_step();
  bool factor_newton();
  /// The Newton step for the LQ gradients (gradient_x, gradient_u, gradient_t) and defects (e, eg): writes
  /// (step_x, step_u, step_t), the dynamics multipliers step_pi and the general rows' step_y.
  void solve_newton(const Vectors& gradient_x, const Vectors& gradient_u, const Vectors& gradient_t,
                    const Vectors& defects, const Vectors& row_defects, Vectors& step_x, Vectors& step_u,
                    Vectors& step_t, Vectors& step_pi, Vectors& step_y);
  bool step_finite() const;
  // ---------------------------------------------------------------- fmpc_line_search.cpp
  /// Largest step in (0, t] along (du, dx, dt) (bounded blocks) keeping the iterate inside the bounds.
  double step_to_boundary(const Iterate& it, double t);
  /// Real time: backtracking on the predicted ||(r, e)|| from the largest step in (0, t] inside the bounds;
  /// returns the step length accepted (or, accepted false, the last tried).
  double realtime_line_search(double t, double kappa, bool& accepted);
  /// Real time: moves cur by step t, with its residuals predicted.
  void realtime_move(double t, double kappa);
  // ---------------------------------------------------------------- start point (fmpc_solver.cpp)
  /// cur from the warm start (or cold: inputs inside their bounds, states simulated), inside the bounds.
  void initial_point(const OcpQpSolution* warm);
  void initial_primal(const OcpQpSolution* warm, double margin);
  void initial_equality_multipliers(const OcpQpSolution* warm_duals);  // pi, y
  void initial_bound_multipliers(const OcpQpSolution* warm_duals);
  void raise_bound_multipliers(double floor);  // to at least floor / slack (centring of warm duals)
  // ---------------------------------------------------------------- real-time driver (fmpc_realtime.cpp)
  FmpcInfo solve_realtime();
  // ---------------------------------------------------------------- accurate driver (fmpc_accurate.cpp)
  FmpcInfo solve_accurate();
  /// Evaluates the start point (it is the best so far) and the scaled tolerances that match the caller's.
  AccurateTolerances start_accurate();
  /// The stopping test at iteration it: true with info.status set when the iterations end (solved, or
  /// stopped at the accuracy limit); evaluates cur first if its residuals were predicted and look converged.
  bool accurate_converged(AccurateTolerances& tol, bool& cur_exact, int it, FmpcInfo& info);
  /// The complementarity Hessian (sigma) and the predictor's LQ gradient (hx, hu, ht) at cur.
  void predictor_system();
  /// The largest step in (0, 1] along the affine (predictor) direction keeping slacks and multipliers >= 0.
  double affine_step_length();
  /// Mehrotra's centring target sigma mu, sigma = (mu_aff / mu)^3 (not below a tenth of tol_mu).
  double centring_target(double alpha_aff, double tol_mu);
  /// The corrector's LQ gradient: the predictor's with the complementarity targets of `target`.
  void corrector_gradient(double target);
  /// Forms the corrector's bound multiplier steps (in trial's multipliers) and returns its step length.
  double corrector_step_length(double target);
  /// cur += a (step), residuals predicted; keeps the best iterate.
  void accurate_update(double a);
  /// The certificate check, the best iterate evaluated and reported, its final status.
  void finish_accurate(FmpcInfo& info);
  // ---------------------------------------------------------------- solution
  void write_solution(const Iterate& it);
  void report(FmpcInfo& info, const Kkt& kkt) const;
};

/// z += M v and z += M' v for the (small) general-row matrices, without temporaries.
inline void add_product(VectorXd& z, const MatrixXd& M, const VectorXd& v) {
  for (Index j = 0; j < M.cols(); ++j) z += v[j] * M.col(j);
}
inline void add_transposed_product(VectorXd& z, const MatrixXd& M, const VectorXd& v) {
  for (Index j = 0; j < M.cols(); ++j) z[j] += M.col(j).dot(v);
}

/// Push z inside [lb, ub] by margin (at most a quarter of the interval).
void project_inside(VectorXd& z, const VectorXd& lb, const VectorXd& ub, double margin);

}  // namespace semiactive::solver::detail
