#pragma once
/// Internal: the Newton step of a stage-wise barrier problem as an LQ problem, by a Riccati recursion.
///
///   minimise  sum_k 1/2 [dx;du]'[Q_k+diag(sx_k) S_k'; S_k R_k+diag(su_k)][dx;du] + gx_k'dx_k + gu_k'du_k
///   subject to dx_{k+1} = A_k dx_k + B_k du_k + e_k,  dx_0 = 0.
///
/// factor() costs O(N (nx^3 + nx^2 nu + nu^3)), solve() O(N (nx^2 + nx nu)); all storage is made by the
/// constructor, neither allocates. The multipliers returned are those of the LQ problem:
/// pi_k = P_{k+1} dx_{k+1} + p_{k+1}, the full (not incremental) multipliers of the dynamics.
///
/// All products are padded-block kernels (padded_kernels.hpp) on the data of a PaddedStageData:
///   PB = P B, Ruu = R + su + B'(PB) = L D L' (L unit lower), G = S' + A'(PB), Z = G L^-T, W = Z D^-1,
///   K' = -W L^-1 (= -G Ruu^-1), P_k = Q + sx + A'(P A) - W Z' (= ... - G Ruu^-1 G').
#include <vector>

#include <Eigen/Core>

#include "padded_stage_data.hpp"

namespace semiactive::solver::detail {

using Vectors = std::vector<Eigen::VectorXd>;
using Matrices = std::vector<Eigen::MatrixXd>;

/// Dense additions to the stage Hessians, [Q S'; S R] + [Q_k St_k; St_k' R_k] (the general rows' C'Sigma C,
/// C'Sigma D, D'Sigma D), padded as the blocks of PaddedStageData; active[k]: stage k has any.
struct StageHessianTerms {
  StageHessianTerms(Eigen::Index N, Eigen::Index nx, Eigen::Index nu)
      : Q(static_cast<std::size_t>(N) + 1, Eigen::MatrixXd::Zero(padded(nx), nx)),
        St(static_cast<std::size_t>(N), Eigen::MatrixXd::Zero(padded(nx), nu)),
        R(static_cast<std::size_t>(N), Eigen::MatrixXd::Zero(padded(nu), nu)),
        active(static_cast<std::size_t>(N) + 1, false) {}
  std::vector<Eigen::MatrixXd> Q, St, R;  // N+1 of nxp x nx, N of nxp x nu, N of nup x nu
  std::vector<bool> active;               // N+1
};

class RiccatiRecursion {
 public:
  RiccatiRecursion(Eigen::Index N, Eigen::Index nx, Eigen::Index nu);

  /// Factorise for the Hessian blocks of d (sx indexed 0..N, entry 0 unused; su 0..N-1).
  /// Returns false if some reduced input Hessian is not positive definite.
  /// regularisation is added to the diagonal of every reduced input Hessian (0: exact Newton step); terms,
  /// when given, are added to the stage Hessians of its active stages.
  bool factor(const PaddedStageData& d, const Vectors& sx, const Vectors& su, double regularisation = 0.0,
              const StageHessianTerms* terms = nullptr);

  /// Solve for the gradients gx (0..N, entry 0 unused), gu, defects e; writes dx (0..N, dx_0 = 0), du, pi.
  void solve(const PaddedStageData& d, const Vectors& gx, const Vectors& gu, const Vectors& e, Vectors& dx,
             Vectors& du, Vectors& pi);

  /// What the last successful factor() added to the diagonal of the reduced input Hessian of stage k (0
  /// without regularisation): the step then solves the LQ problem with R_k + input_shift(k) I, which a caller
  /// that predicts the residual along the step has to take into account.
  double input_shift(Eigen::Index k) const { return shift_[k]; }

 private:
  Eigen::Index N_, nx_, nu_, nxp_, nup_;
  Matrices P_;             // N+1 of nxp x nx, symmetric to rounding (both triangles; P_0 unused)
  Eigen::MatrixXd L_;      // nup x nu: L D L' of R + su + B'PB (of the stage at hand)
  Vectors dinv_;           // N of nu: 1 / diag(D)
  Matrices coefficients_;  // N of nu x nu: -L (strict lower triangle), the substitutions' coefficients
  Eigen::VectorXd pivot_, row_scratch_;  // nu: D, and L_jl d_l of the row being factorised
  Matrices Kt_;                          // N of nxp x nu: K' (K_0 unused: dx_0 = 0)
  Vectors p_;                            // N+1 of nxp
  Vectors kff_;                          // N of nu
  Eigen::VectorXd shift_;                // N: regularisation added to the diagonal of R + su + B'PB
  Eigen::MatrixXd PA_, PB_, Zt_, Wt_;
  Eigen::VectorXd w_, ru_;
};

}  // namespace semiactive::solver::detail
