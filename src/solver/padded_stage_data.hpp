#pragma once
/// Internal: the (scaled) stage matrices of an OcpQp as padded blocks (see padded_kernels.hpp), with the
/// transposes the Riccati recursion and the residuals need, so that every product is a padded-block kernel.
/// Sized by the constructor; load() copies without allocating.
#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "padded_kernels.hpp"

namespace semiactive::solver::detail {

/// The padded blocks of one matrix of every stage, where consecutive stages with the same matrix share one
/// block: a model that does not change over the horizon (the usual MPC case) is then stored once, and the
/// Newton step's products read it from the L1 cache instead of streaming N copies from L2. Blocks for all
/// stages are made by the constructor; own() and share() only change which one a stage reads.
class StageBlocks {
 public:
  StageBlocks(Eigen::Index count, Eigen::Index rows, Eigen::Index cols)
      : pool_(static_cast<std::size_t>(count), Eigen::MatrixXd::Zero(rows, cols)),
        index_(static_cast<std::size_t>(count)) {
    for (std::size_t k = 0; k < index_.size(); ++k) index_[k] = k;
  }
  const Eigen::MatrixXd& operator[](std::size_t k) const { return pool_[index_[k]]; }
  /// Stage k's own block, to be written.
  Eigen::MatrixXd& own(std::size_t k) {
    index_[k] = k;
    return pool_[k];
  }
  /// Stage k (> 0) reads the block of stage k-1.
  void share_previous(std::size_t k) { index_[k] = index_[k - 1]; }
  /// True when stages k and j read the same block.
  bool same(std::size_t k, std::size_t j) const { return index_[k] == index_[j]; }

 private:
  std::vector<Eigen::MatrixXd> pool_;
  std::vector<std::size_t> index_;
};

struct PaddedStageData {
  using Matrices = std::vector<Eigen::MatrixXd>;

  PaddedStageData(Eigen::Index stages, Eigen::Index states, Eigen::Index inputs)
      : N(stages),
        nx(states),
        nu(inputs),
        nxp(padded(nx)),
        nup(padded(nu)),
        A(stages, nxp, states),
        At(stages, nxp, states),
        B(stages, nxp, inputs),
        Bt(stages, nup, states),
        Q(stages + 1, nxp, states),
        S(stages, nup, states),
        St(stages, nxp, inputs),
        R(stages, nup, inputs) {}

  /// Copies A, B, Q, S, R (the logical sizes) and forms the transposes, one block per stage. No allocation.
  void load(const Matrices& a, const Matrices& b, const Matrices& q, const Matrices& s, const Matrices& r) {
    for (std::size_t k = 0; k <= static_cast<std::size_t>(N); ++k) {
      copy_padded(Q.own(k), q[k]);
      if (k == static_cast<std::size_t>(N)) break;
      copy_padded(A.own(k), a[k]);
      copy_padded(At.own(k), a[k].transpose());
      copy_padded(B.own(k), b[k]);
      copy_padded(Bt.own(k), b[k].transpose());
      copy_padded(S.own(k), s[k]);
      copy_padded(St.own(k), s[k].transpose());
      copy_padded(R.own(k), r[k]);
    }
  }

  /// True when stages k and j read the same blocks of every matrix.
  bool same_stage(std::size_t k, std::size_t j) const {
    return A.same(k, j) && B.same(k, j) && Q.same(k, j) && S.same(k, j) && R.same(k, j);
  }

  Eigen::Index N, nx, nu, nxp, nup;  // nxp, nup: padded row counts
  StageBlocks A, At;                 // N of nxp x nx (At shares as A does)
  StageBlocks B;                     // N of nxp x nu
  StageBlocks Bt;                    // N of nup x nx (as B)
  StageBlocks Q;                     // N+1 of nxp x nx
  StageBlocks S;                     // N of nup x nx
  StageBlocks St;                    // N of nxp x nu (as S)
  StageBlocks R;                     // N of nup x nu
};

}  // namespace semiactive::solver::detail
