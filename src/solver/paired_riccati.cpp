#include "paired_riccati.hpp"

namespace semiactive::solver::detail {
namespace {

using Eigen::Index;

/// Flops of one stage of RiccatiRecursion::factor on padded blocks:
/// P B, B'(P B), A'(P B), W Z', P A and A'(P A).
double factor_flops(Index nx, Index nu) {
  const auto nxp = static_cast<double>(padded(nx)), nup = static_cast<double>(padded(nu));
  const auto x = static_cast<double>(nx), u = static_cast<double>(nu);
  return 2.0 * (3.0 * nxp * x * u + nup * x * u + 2.0 * nxp * x * x);
}

/// The logical r x c top-left part of the padded block `from`, transposed into the padded block `to`.
void transpose_into(Eigen::MatrixXd& to, const Eigen::MatrixXd& from, Index r, Index c) {
  for (Index j = 0; j < c; ++j)
    for (Index i = 0; i < r; ++i) to(j, i) = from(i, j);
}

}  // namespace

bool PairedRiccati::pays_off(Eigen::Index nx, Eigen::Index nu) {
  return factor_flops(nx, 2 * nu) <= 0.8 * 2.0 * factor_flops(nx, nu);
}

PairedRiccati::PairedRiccati(Eigen::Index N, Eigen::Index nx, Eigen::Index nu)
    : N_(N),
      nx_(nx),
      nu_(nu),
      blocks_((N + 1) / 2),
      c_(blocks_, nx, 2 * nu),
      inner_(blocks_, nx, 2 * nu),
      csx_(static_cast<std::size_t>(blocks_) + 1, Eigen::VectorXd::Zero(nx)),
      csu_(static_cast<std::size_t>(blocks_), Eigen::VectorXd::Zero(2 * nu)),
      cgx_(static_cast<std::size_t>(blocks_) + 1, Eigen::VectorXd::Zero(nx)),
      cgu_(static_cast<std::size_t>(blocks_), Eigen::VectorXd::Zero(2 * nu)),
      ce_(static_cast<std::size_t>(blocks_), Eigen::VectorXd::Zero(nx)),
      cdx_(static_cast<std::size_t>(blocks_) + 1, Eigen::VectorXd::Zero(nx)),
      cdu_(static_cast<std::size_t>(blocks_), Eigen::VectorXd::Zero(2 * nu)),
      cpi_(static_cast<std::size_t>(blocks_), Eigen::VectorXd::Zero(nx)),
      QA_(Eigen::MatrixXd::Zero(padded(nx), nx)),
      QB_(Eigen::MatrixXd::Zero(padded(nx), nu)),
      h_(Eigen::VectorXd::Zero(padded(nx))) {}

void PairedRiccati::pair_stages(const PaddedStageData& d) {
  const Index nx = nx_, nu = nu_, nxp = d.nxp, mpx = nxp / kPacket;
  for (Index j = 0; j < blocks_; ++j) {
    const auto b = static_cast<std::size_t>(j), k = static_cast<std::size_t>(2 * j);
    // A pair made of the same stage data as the pair before has the same pair stage: share its blocks.
    if (j > 0 && paired(j) && d.same_stage(k, k - 2) && d.same_stage(k + 1, k - 1)) {
      for (StageBlocks* m : {&c_.A, &c_.At, &c_.B, &c_.Bt, &c_.Q, &c_.S, &c_.St, &c_.R}) m->share_previous(b);
      continue;
    }
    Eigen::MatrixXd &Ab = c_.A.own(b), &Bb = c_.B.own(b), &Qb = c_.Q.own(b), &Sb = c_.S.own(b),
                    &Stb = c_.St.own(b), &Rb = c_.R.own(b);
    if (!paired(j)) {  // the single last stage, with nu dummy inputs (R = I, B = S = 0)
      Ab = d.A[k];
      Qb = d.Q[k];
      Bb.setZero();
      Bb.leftCols(nu) = d.B[k];
      Stb.setZero();
      Stb.leftCols(nu) = d.St[k];
      Rb.setZero();
      Rb.topLeftCorner(d.nup, nu) = d.R[k];
      for (Index i = nu; i < 2 * nu; ++i) Rb(i, i) = 1.0;
    } else {
      const Eigen::MatrixXd &A0 = d.A[k], &At0 = d.At[k], &B0 = d.B[k], &Q1 = d.Q[k + 1], &St1 = d.St[k + 1];
      gemm<Op::set>(QA_.data(), nxp, Q1.data(), nxp, A0.data(), 1, nxp, mpx, nx, nx);
      gemm<Op::set>(QB_.data(), nxp, Q1.data(), nxp, B0.data(), 1, nxp, mpx, nx, nu);
      // Qb = Q_2j + A'(Q A): the first block's is not used (x_0 is fixed), but the next block may share it.
      gemm<Op::add>(Qb.data(), d.Q[k].data(), nxp, At0.data(), nxp, QA_.data(), 1, nxp, mpx, nx, nx);
      // Sb' = [S_2j' + A'(Q B), A' S_2j+1'].
      gemm<Op::add>(Stb.data(), d.St[k].data(), nxp, At0.data(), nxp, QB_.data(), 1, nxp, mpx, nx, nu);
      gemm<Op::set>(Stb.data() + nu * nxp, nxp, At0.data(), nxp, St1.data(), 1, nxp, mpx, nx, nu);
      // Rb: small blocks, element-wise.
      for (Index c = 0; c < nu; ++c) {
        for (Index r = 0; r < nu; ++r) {
          double quad = d.R[k](r, c), cross = 0.0;  // R + B'Q B, and B' S_2j+1'
          for (Index l = 0; l < nx; ++l) {
            quad += B0(l, r) * QB_(l, c);
            cross += B0(l, r) * St1(l, c);
          }
          Rb(r, c) = quad;
          Rb(r, nu + c) = cross;
          Rb(nu + c, r) = cross;
          Rb(nu + r, nu + c) = d.R[k + 1](r, c);
        }
      }
      // Ab = A_2j+1 A_2j, Bb = [A_2j+1 B_2j, B_2j+1].
      gemm<Op::set>(Ab.data(), nxp, d.A[k + 1].data(), nxp, A0.data(), 1, nxp, mpx, nx, nx);
      gemm<Op::set>(Bb.data(), nxp, d.A[k + 1].data(), nxp, B0.data(), 1, nxp, mpx, nx, nu);
      Bb.middleCols(nu, nu) = d.B[k + 1];
    }
    transpose_into(c_.At.own(b), Ab, nx, nx);
    transpose_into(c_.Bt.own(b), Bb, nx, 2 * nu);
    transpose_into(Sb, Stb, nx, 2 * nu);
  }
  c_.Q.own(static_cast<std::size_t>(blocks_)) = d.Q[static_cast<std::size_t>(N_)];
}

bool PairedRiccati::factor(const Vectors& sx, const Vectors& su, double regularisation) {
  const Index nu = nu_;
  for (Index j = 0; j < blocks_; ++j) {
    const auto b = static_cast<std::size_t>(j), k = static_cast<std::size_t>(2 * j);
    if (j > 0) csx_[b] = sx[k];
    csu_[b].head(nu) = su[k];
    if (paired(j))
      csu_[b].tail(nu) = su[k + 1];
    else
      csu_[b].tail(nu).setZero();
  }
  csx_[static_cast<std::size_t>(blocks_)] = sx[static_cast<std::size_t>(N_)];
  return inner_.factor(c_, csx_, csu_, regularisation);
}

void PairedRiccati::solve(const PaddedStageData& d, const Vectors& gx, const Vectors& gu, const Vectors& e,
                          Vectors& dx, Vectors& du, Vectors& pi) {
  const Index nx = nx_, nu = nu_, nxp = d.nxp, nup = d.nup;
  // Gradients and defects of the pair stages: with dx_{k+1} = A dx_k + B du_k + e_k (k = 2j), stage k+1
  // adds h = gx_{k+1} + Q_{k+1} e_k to the gradient of dx_{k+1} and S_{k+1} e_k to that of du_{k+1}.
  for (Index j = 0; j < blocks_; ++j) {
    const auto b = static_cast<std::size_t>(j), k = static_cast<std::size_t>(2 * j);
    Eigen::VectorXd &g = cgx_[b], &gb = cgu_[b];
    if (!paired(j)) {
      ce_[b] = e[k];
      if (j > 0) g = gx[k];
      gb.head(nu) = gu[k];
      gb.tail(nu).setZero();
      continue;
    }
    h_.head(nx) = gx[k + 1];
    gemv<Op::add>(h_.data(), nx, d.Q[k + 1].data(), nxp, e[k].data(), nx);
    ce_[b] = e[k + 1];
    gemv<Op::add>(ce_[b].data(), nx, d.A[k + 1].data(), nxp, e[k].data(), nx);
    if (j > 0) {
      g = gx[k];
      gemv<Op::add>(g.data(), nx, d.At[k].data(), nxp, h_.data(), nx);
    }
    gb.head(nu) = gu[k];
    gb.tail(nu) = gu[k + 1];
    gemv<Op::add>(gb.data(), nu, d.Bt[k].data(), nup, h_.data(), nx);
    gemv<Op::add>(gb.data() + nu, nu, d.S[k + 1].data(), nup, e[k].data(), nx);
  }
  cgx_[static_cast<std::size_t>(blocks_)] = gx[static_cast<std::size_t>(N_)];
  inner_.solve(c_, cgx_, cgu_, ce_, cdx_, cdu_, cpi_);
  // Back to the stages: the eliminated state from its dynamics, the multiplier of the first dynamics of a
  // pair from stationarity at the eliminated state, pi_k = gx + Q dx + S'du (stage k+1) + A_{k+1}' pi_{k+1}.
  for (Index j = 0; j < blocks_; ++j) {
    const auto b = static_cast<std::size_t>(j), k = static_cast<std::size_t>(2 * j);
    dx[k] = cdx_[b];
    du[k] = cdu_[b].head(nu);
    if (!paired(j)) {
      pi[k] = cpi_[b];
      continue;
    }
    du[k + 1] = cdu_[b].tail(nu);
    dx[k + 1] = e[k];
    if (j > 0) gemv<Op::add>(dx[k + 1].data(), nx, d.A[k].data(), nxp, dx[k].data(), nx);
    gemv<Op::add>(dx[k + 1].data(), nx, d.B[k].data(), nxp, du[k].data(), nu);
    pi[k + 1] = cpi_[b];
    pi[k] = gx[k + 1];
    gemv<Op::add>(pi[k].data(), nx, d.Q[k + 1].data(), nxp, dx[k + 1].data(), nx);
    gemv<Op::add>(pi[k].data(), nx, d.St[k + 1].data(), nxp, du[k + 1].data(), nu);
    gemv<Op::add>(pi[k].data(), nx, d.At[k + 1].data(), nxp, pi[k + 1].data(), nx);
  }
  dx[static_cast<std::size_t>(N_)] = cdx_[static_cast<std::size_t>(blocks_)];
}

}  // namespace semiactive::solver::detail
