#include "riccati_recursion.hpp"

#include <algorithm>

namespace semiactive::solver::detail {
namespace {

using Eigen::Index;
using Packet = Eigen::internal::packet_traits<double>::type;
constexpr Index kPacket = sizeof(Packet) / sizeof(double);

// C(i, j) (+)= alpha * X.col(i) . Y.col(j) for an MR x NR block: dot products of contiguous columns,
// accumulated in registers over the inner dimension k (Eigen's portable packets, scalar tail).
template <int MR, int NR>
inline void tn_block(double* C, Index ldc, const double* X, Index ldx, const double* Y, Index ldy, Index k,
                     double alpha, bool accumulate) {
  Packet acc[MR][NR];
  for (int r = 0; r < MR; ++r)
    for (int c = 0; c < NR; ++c) acc[r][c] = Eigen::internal::pset1<Packet>(0.0);
  Index l = 0;
  for (; l + kPacket <= k; l += kPacket) {
    Packet a[MR], b[NR];
    for (int r = 0; r < MR; ++r) a[r] = Eigen::internal::ploadu<Packet>(X + r * ldx + l);
    for (int c = 0; c < NR; ++c) b[c] = Eigen::internal::ploadu<Packet>(Y + c * ldy + l);
    for (int r = 0; r < MR; ++r)
      for (int c = 0; c < NR; ++c) acc[r][c] = Eigen::internal::pmadd(a[r], b[c], acc[r][c]);
  }
  for (int r = 0; r < MR; ++r)
    for (int c = 0; c < NR; ++c) {
      double sum = Eigen::internal::predux(acc[r][c]);
      for (Index t = l; t < k; ++t) sum += X[r * ldx + t] * Y[c * ldy + t];
      double& out = C[r + c * ldc];
      out = accumulate ? out + alpha * sum : alpha * sum;
    }
}

/// C (+)= alpha * X' Y with X (k x m), Y (k x n), C (m x n), all column-major and contiguous. With lower,
/// only the blocks on or below the diagonal are computed (some entries just above it are written too).
void tn_product(Eigen::MatrixXd& C, const Eigen::MatrixXd& X, const Eigen::MatrixXd& Y, double alpha,
                bool accumulate, bool lower = false) {
  const Index m = X.cols(), n = Y.cols(), k = X.rows();
  const Index ldc = C.rows(), ldx = X.rows(), ldy = Y.rows();
  double* c = C.data();
  const double* x = X.data();
  const double* y = Y.data();
  for (Index j = 0; j < n; j += 2) {
    const bool two_cols = j + 1 < n;
    const double* yj = y + j * ldy;
    Index i = lower ? j : 0;
    for (; i + 4 <= m; i += 4) {
      if (two_cols)
        tn_block<4, 2>(c + i + j * ldc, ldc, x + i * ldx, ldx, yj, ldy, k, alpha, accumulate);
      else
        tn_block<4, 1>(c + i + j * ldc, ldc, x + i * ldx, ldx, yj, ldy, k, alpha, accumulate);
    }
    for (; i < m; i += 2) {
      double* cij = c + i + j * ldc;
      const double* xi = x + i * ldx;
      if (i + 1 < m) {
        if (two_cols)
          tn_block<2, 2>(cij, ldc, xi, ldx, yj, ldy, k, alpha, accumulate);
        else
          tn_block<2, 1>(cij, ldc, xi, ldx, yj, ldy, k, alpha, accumulate);
      } else {
        if (two_cols)
          tn_block<1, 2>(cij, ldc, xi, ldx, yj, ldy, k, alpha, accumulate);
        else
          tn_block<1, 1>(cij, ldc, xi, ldx, yj, ldy, k, alpha, accumulate);
      }
    }
  }
}

}  // namespace

RiccatiRecursion::RiccatiRecursion(Eigen::Index N, Eigen::Index nx, Eigen::Index nu)
    : N_(N),
      nx_(nx),
      nu_(nu),
      P_(N + 1, Eigen::MatrixXd::Zero(nx, nx)),
      K_(N, Eigen::MatrixXd::Zero(nu, nx)),
      p_(N + 1, Eigen::VectorXd::Zero(nx)),
      kff_(N, Eigen::VectorXd::Zero(nu)),
      PA_(nx, nx),
      PB_(nx, nu),
      Y_(nu, nx),
      Ruu_(nu, nu),
      w_(nx),
      ru_(nu) {
  llt_.reserve(N);
  for (Eigen::Index k = 0; k < N; ++k) {
    llt_.emplace_back(nu);
    llt_.back().compute(Eigen::MatrixXd::Identity(nu, nu));  // sizes the internal storage
  }
}

bool RiccatiRecursion::factor(const Matrices& A, const Matrices& B, const Matrices& Q, const Matrices& S,
                              const Matrices& R, const Vectors& sx, const Vectors& su,
                              double regularisation) {
  const auto N = static_cast<std::size_t>(N_);
  P_[N] = Q[N];
  P_[N].diagonal() += sx[N];
  for (std::size_t k = N; k-- > 0;) {
    const Eigen::MatrixXd& P = P_[k + 1];  // symmetric, both triangles stored
    tn_product(PB_, P, B[k], 1.0, false);  // P B = P' B
    Ruu_ = R[k];
    Ruu_.diagonal() += su[k];
    tn_product(Ruu_, B[k], PB_, 1.0, true);
    if (regularisation > 0)
      Ruu_.diagonal().array() += regularisation * (1.0 + Ruu_.diagonal().cwiseAbs().maxCoeff());
    llt_[k].compute(Ruu_);
    if (llt_[k].info() != Eigen::Success) return false;
    if (k == 0) break;  // x_0 is fixed: neither K_0 nor P_0 is needed
    // Rux = S + B'PA, Y = L^{-1} Rux, K = -Ruu^{-1} Rux, P_k = Q + sx + A'PA - Y'Y.
    // Only the lower triangle of P_k is computed (A'PA and Y'Y are symmetric), then mirrored.
    tn_product(PA_, P, A[k], 1.0, false);
    Y_ = S[k];
    tn_product(Y_, PB_, A[k], 1.0, true);
    llt_[k].matrixL().solveInPlace(Y_);
    K_[k] = Y_;
    llt_[k].matrixU().solveInPlace(K_[k]);
    K_[k] *= -1.0;
    Eigen::MatrixXd& Pk = P_[k];
    Pk = Q[k];
    Pk.diagonal() += sx[k];
    tn_product(Pk, A[k], PA_, 1.0, true, true);
    tn_product(Pk, Y_, Y_, -1.0, true, true);
    Pk.triangularView<Eigen::StrictlyUpper>() = Pk.transpose();
  }
  return true;
}

void RiccatiRecursion::solve(const Matrices& A, const Matrices& B, const Vectors& gx, const Vectors& gu,
                             const Vectors& e, Vectors& dx, Vectors& du, Vectors& pi) {
  const auto N = static_cast<std::size_t>(N_);
  p_[N] = gx[N];
  for (std::size_t k = N; k-- > 0;) {
    w_ = p_[k + 1];
    w_.noalias() += P_[k + 1] * e[k];
    ru_ = gu[k];
    ru_.noalias() += B[k].transpose() * w_;
    kff_[k] = ru_;
    llt_[k].solveInPlace(kff_[k]);
    kff_[k] *= -1.0;
    if (k == 0) break;
    p_[k] = gx[k];
    p_[k].noalias() += A[k].transpose() * w_;
    p_[k].noalias() += K_[k].transpose() * ru_;
  }
  dx[0].setZero();
  for (std::size_t k = 0; k < N; ++k) {
    du[k] = kff_[k];
    if (k > 0) du[k].noalias() += K_[k] * dx[k];
    dx[k + 1] = e[k];
    dx[k + 1].noalias() += A[k] * dx[k];
    dx[k + 1].noalias() += B[k] * du[k];
    pi[k] = p_[k + 1];
    pi[k].noalias() += P_[k + 1] * dx[k + 1];
  }
}

}  // namespace semiactive::solver::detail
