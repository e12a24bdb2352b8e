#pragma once
/// Internal: the Newton step of the stage-wise LQ problem of riccati_recursion.hpp by partial condensing.
///
/// The stages are taken in pairs, (0, 1), (2, 3), ..., and the state inside each pair, x_{2j+1}, is
/// eliminated through its dynamics: the pair becomes one stage of 2 nu inputs,
///   x_{2j+2} = Ab x_{2j} + Bb [u_2j; u_2j+1] + eb,  Ab = A_{2j+1} A_2j,  Bb = [A_{2j+1} B_2j, B_2j+1],
/// and the Riccati recursion runs on ceil(N / 2) such stages. Each stage of the recursion costs about as much
/// in its nx^3 products (P A, A'(P A)) whatever its number of inputs, so when nu is small against nx the
/// factorisation takes 35-40 % fewer flops (37 % at nx 18, nu 4; Axehill 2015, "Controlling the level of
/// sparsity in MPC").
///
/// It applies when the eliminated states have no barrier Hessian (no finite bounds): the pair stage's Hessian
///   Qb = Q_2j + A'Q A,  Sb = [S_2j + B'Q A; S_2j+1 A],  Rb = [R_2j + B'Q B, B'S_2j+1'; S_2j+1 B, R_2j+1]
/// (A, B of stage 2j, Q of stage 2j+1) then depends on the stage data only: pair_stages() forms it once per
/// problem, and factor() only adds the input barrier diagonal. With N odd the last block is the single stage
/// N-1, given nu inputs more with R = I and B = S = 0, whose step is exactly zero.
///
/// The step returned is the LQ problem's exact Newton step (dx, du, pi for all the original stages, as
/// RiccatiRecursion returns it); only the rounding differs. Nothing allocates after construction.
#include <Eigen/Core>

#include "padded_stage_data.hpp"
#include "riccati_recursion.hpp"

namespace semiactive::solver::detail {

class PairedRiccati {
 public:
  PairedRiccati(Eigen::Index N, Eigen::Index nx, Eigen::Index nu);

  /// True when pairing the stages saves flops for these sizes (a model of the padded kernels' work: at least
  /// 20 % of the factorisation, which leaves room for the condensing and the longer step expansion).
  static bool pays_off(Eigen::Index nx, Eigen::Index nu);

  /// True for the states the pairing eliminates: x_k with k odd and k < N.
  static bool eliminated(Eigen::Index k, Eigen::Index N) { return k % 2 == 1 && k < N; }

  /// Forms the pair stage data from the stage data d (call again whenever d changes).
  void pair_stages(const PaddedStageData& d);

  /// As RiccatiRecursion::factor; sx must be zero on the eliminated states (their entries are not read).
  bool factor(const Vectors& sx, const Vectors& su, double regularisation = 0.0);

  /// As RiccatiRecursion::solve, on the data d last given to pair_stages().
  void solve(const PaddedStageData& d, const Vectors& gx, const Vectors& gu, const Vectors& e, Vectors& dx,
             Vectors& du, Vectors& pi);

  /// What the last factor() added to the diagonal of the reduced input Hessian of original stage k.
  double input_shift(Eigen::Index k) const { return inner_.input_shift(k / 2); }

 private:
  bool paired(Eigen::Index j) const { return 2 * j + 1 < N_; }

  Eigen::Index N_, nx_, nu_, blocks_;
  PaddedStageData c_;  // the pair stages (blocks_ of nx states, 2 nu inputs)
  RiccatiRecursion inner_;
  Vectors csx_, csu_, cgx_, cgu_, ce_, cdx_, cdu_, cpi_;
  Eigen::MatrixXd QA_, QB_;  // Q_{2j+1} A_2j, Q_{2j+1} B_2j (padded)
  Eigen::VectorXd h_;        // gx_{2j+1} + Q_{2j+1} e_2j (padded)
};

}  // namespace semiactive::solver::detail
