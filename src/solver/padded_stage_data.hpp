#pragma once
/// Internal: the (scaled) stage matrices of an OcpQp as padded blocks (see padded_kernels.hpp), with the
/// transposes the Riccati recursion and the residuals need, so that every product is a padded-block kernel.
/// Sized by the constructor; load() copies without allocating.
#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "padded_kernels.hpp"

namespace semiactive::solver::detail {

struct PaddedStageData {
  using Matrices = std::vector<Eigen::MatrixXd>;

  PaddedStageData(Eigen::Index stages, Eigen::Index states, Eigen::Index inputs)
      : N(stages),
        nx(states),
        nu(inputs),
        nxp(padded(nx)),
        nup(padded(nu)),
        A(zeros(stages, nxp, states)),
        At(zeros(stages, nxp, states)),
        B(zeros(stages, nxp, inputs)),
        Bt(zeros(stages, nup, states)),
        Q(zeros(stages + 1, nxp, states)),
        S(zeros(stages, nup, states)),
        St(zeros(stages, nxp, inputs)),
        R(zeros(stages, nup, inputs)) {}

  /// Copies A, B, Q, S, R (the logical sizes) and forms the transposes. No allocation.
  void load(const Matrices& a, const Matrices& b, const Matrices& q, const Matrices& s, const Matrices& r) {
    for (std::size_t k = 0; k <= static_cast<std::size_t>(N); ++k) {
      copy_padded(Q[k], q[k]);
      if (k == static_cast<std::size_t>(N)) break;
      copy_padded(A[k], a[k]);
      copy_padded(At[k], a[k].transpose());
      copy_padded(B[k], b[k]);
      copy_padded(Bt[k], b[k].transpose());
      copy_padded(S[k], s[k]);
      copy_padded(St[k], s[k].transpose());
      copy_padded(R[k], r[k]);
    }
  }

  Eigen::Index N, nx, nu, nxp, nup;  // nxp, nup: padded row counts
  Matrices A, At;                    // N of nxp x nx
  Matrices B;                        // N of nxp x nu
  Matrices Bt;                       // N of nup x nx
  Matrices Q;                        // N+1 of nxp x nx
  Matrices S;                        // N of nup x nx
  Matrices St;                       // N of nxp x nu
  Matrices R;                        // N of nup x nu

 private:
  static Matrices zeros(Eigen::Index count, Eigen::Index rows, Eigen::Index cols) {
    return Matrices(static_cast<std::size_t>(count), Eigen::MatrixXd::Zero(rows, cols));
  }
};

}  // namespace semiactive::solver::detail
