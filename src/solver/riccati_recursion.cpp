#include "riccati_recursion.hpp"

namespace semiactive::solver::detail {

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
    const Eigen::MatrixXd& P = P_[k + 1];
    PB_.noalias() = P * B[k];
    Ruu_ = R[k];
    Ruu_.diagonal() += su[k];
    Ruu_.noalias() += B[k].transpose() * PB_;
    if (regularisation > 0)
      Ruu_.diagonal().array() += regularisation * (1.0 + Ruu_.diagonal().cwiseAbs().maxCoeff());
    llt_[k].compute(Ruu_);
    if (llt_[k].info() != Eigen::Success) return false;
    if (k == 0) break;  // x_0 is fixed: neither K_0 nor P_0 is needed
    // Rux = S + B'PA, Y = L^{-1} Rux, K = -Ruu^{-1} Rux, P_k = Q + sx + A'PA - Y'Y.
    PA_.noalias() = P * A[k];
    Y_ = S[k];
    Y_.noalias() += PB_.transpose() * A[k];
    llt_[k].matrixL().solveInPlace(Y_);
    K_[k] = Y_;
    llt_[k].matrixU().solveInPlace(K_[k]);
    K_[k] *= -1.0;
    Eigen::MatrixXd& Pk = P_[k];
    Pk = Q[k];
    Pk.diagonal() += sx[k];
    Pk.noalias() += A[k].transpose() * PA_;
    Pk.noalias() -= Y_.transpose() * Y_;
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
