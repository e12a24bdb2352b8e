#include "riccati_recursion.hpp"

#include <cmath>

namespace semiactive::solver::detail {
namespace {

using Eigen::Index;

/// In-place lower Cholesky factor of the n x n matrix m (column-major, leading dimension ld); dinv gets the
/// reciprocals of the diagonal. False if a pivot is not positive (or not finite).
bool cholesky(double* m, Index ld, Index n, double* dinv) {
  for (Index j = 0; j < n; ++j) {
    double d = m[j + j * ld];
    for (Index l = 0; l < j; ++l) d -= m[j + l * ld] * m[j + l * ld];
    if (!(d > 0.0) || !std::isfinite(d)) return false;
    const double s = std::sqrt(d);
    m[j + j * ld] = s;
    dinv[j] = 1.0 / s;
    for (Index i = j + 1; i < n; ++i) {
      double v = m[i + j * ld];
      for (Index l = 0; l < j; ++l) v -= m[i + l * ld] * m[j + l * ld];
      m[i + j * ld] = v * dinv[j];
    }
  }
  return true;
}

/// v := -(L L')^{-1} v for the factor of cholesky().
void cholesky_solve_negated(const double* L, Index ld, Index n, const double* dinv, double* v) {
  for (Index j = 0; j < n; ++j) {
    double s = v[j];
    for (Index l = 0; l < j; ++l) s -= L[j + l * ld] * v[l];
    v[j] = s * dinv[j];
  }
  for (Index j = n; j-- > 0;) {
    double s = v[j];
    for (Index l = j + 1; l < n; ++l) s -= L[l + j * ld] * v[l];
    v[j] = s * dinv[j];
  }
  for (Index j = 0; j < n; ++j) v[j] = -v[j];
}

/// Whole-packet vector operations on padded columns (n a multiple of the packet size).
void axpy(Index n, double a, const double* x, double* y) {
  const Packet pa = Eigen::internal::pset1<Packet>(a);
  for (Index i = 0; i < n; i += kPacket)
    Eigen::internal::pstoreu(y + i, Eigen::internal::pmadd(pa, Eigen::internal::ploadu<Packet>(x + i),
                                                           Eigen::internal::ploadu<Packet>(y + i)));
}
void scale(Index n, double a, double* y) {
  const Packet pa = Eigen::internal::pset1<Packet>(a);
  for (Index i = 0; i < n; i += kPacket)
    Eigen::internal::pstoreu(y + i, Eigen::internal::pmul(pa, Eigen::internal::ploadu<Packet>(y + i)));
}
void copy_scaled(Index n, double a, const double* x, double* y) {
  const Packet pa = Eigen::internal::pset1<Packet>(a);
  for (Index i = 0; i < n; i += kPacket)
    Eigen::internal::pstoreu(y + i, Eigen::internal::pmul(pa, Eigen::internal::ploadu<Packet>(x + i)));
}

}  // namespace

RiccatiRecursion::RiccatiRecursion(Eigen::Index N, Eigen::Index nx, Eigen::Index nu)
    : N_(N),
      nx_(nx),
      nu_(nu),
      nxp_(padded(nx)),
      nup_(padded(nu)),
      P_(N + 1, Eigen::MatrixXd::Zero(nxp_, nx)),
      L_(N, Eigen::MatrixXd::Zero(nup_, nu)),
      dinv_(N, Eigen::VectorXd::Zero(nu)),
      Kt_(N, Eigen::MatrixXd::Zero(nxp_, nu)),
      p_(N + 1, Eigen::VectorXd::Zero(nxp_)),
      kff_(N, Eigen::VectorXd::Zero(nup_)),
      shift_(Eigen::VectorXd::Zero(N)),
      PA_(Eigen::MatrixXd::Zero(nxp_, nx)),
      PB_(Eigen::MatrixXd::Zero(nxp_, nu)),
      Yt_(Eigen::MatrixXd::Zero(nxp_, nu)),
      w_(Eigen::VectorXd::Zero(nxp_)),
      ru_(Eigen::VectorXd::Zero(nup_)) {}

bool RiccatiRecursion::factor(const PaddedStageData& d, const Vectors& sx, const Vectors& su,
                              double regularisation) {
  const auto N = static_cast<std::size_t>(N_);
  const Index nx = nx_, nu = nu_, nxp = nxp_, nup = nup_;
  const Index mpx = nxp / kPacket, mpu = nup / kPacket;
  P_[N] = d.Q[N];
  for (Index i = 0; i < nx; ++i) P_[N](i, i) += sx[N][i];
  for (std::size_t k = N; k-- > 0;) {
    const double* P = P_[k + 1].data();  // symmetric: P B = P' B
    gemm<Op::Set>(PB_.data(), nxp, P, nxp, d.B[k].data(), 1, nxp, mpx, nx, nu);
    Eigen::MatrixXd& L = L_[k];
    gemm<Op::Add>(L.data(), d.R[k].data(), nup, d.Bt[k].data(), nup, PB_.data(), 1, nxp, mpu, nx, nu);
    for (Index i = 0; i < nu; ++i) L(i, i) += su[k][i];
    shift_[static_cast<Index>(k)] = 0.0;
    if (regularisation > 0) {
      shift_[static_cast<Index>(k)] = regularisation * (1.0 + L.diagonal().cwiseAbs().maxCoeff());
      L.diagonal().array() += shift_[static_cast<Index>(k)];
    }
    if (!cholesky(L.data(), nup, nu, dinv_[k].data())) return false;
    if (k == 0) break;  // x_0 is fixed: neither K_0 nor P_0 is needed
    // Y' = (S' + A'PB) L^-T, column by column; K' = -Y' L^-1.
    gemm<Op::Add>(Yt_.data(), d.St[k].data(), nxp, d.At[k].data(), nxp, PB_.data(), 1, nxp, mpx, nx, nu);
    for (Index j = 0; j < nu; ++j) {
      double* y = Yt_.col(j).data();
      for (Index i = 0; i < j; ++i) axpy(nxp, -L(j, i), Yt_.col(i).data(), y);
      scale(nxp, dinv_[k][j], y);
    }
    Eigen::MatrixXd& Kt = Kt_[k];
    for (Index j = nu; j-- > 0;) {
      double* c = Kt.col(j).data();
      copy_scaled(nxp, -1.0, Yt_.col(j).data(), c);
      for (Index i = j + 1; i < nu; ++i) axpy(nxp, -L(i, j), Kt.col(i).data(), c);
      scale(nxp, dinv_[k][j], c);
    }
    // P_k = Q + sx + A'(PA) - Y'Y, both triangles (cheaper than computing one and mirroring it; P_k is
    // then symmetric to rounding only, which the products above do not mind).
    gemm<Op::Set>(PA_.data(), nxp, P, nxp, d.A[k].data(), 1, nxp, mpx, nx, nx);
    Eigen::MatrixXd& Pk = P_[k];
    gemm<Op::Add>(Pk.data(), d.Q[k].data(), nxp, d.At[k].data(), nxp, PA_.data(), 1, nxp, mpx, nx, nx);
    gemm<Op::Sub>(Pk.data(), nxp, Yt_.data(), nxp, Yt_.data(), nxp, 1, mpx, nu, nx);
    for (Index i = 0; i < nx; ++i) Pk(i, i) += sx[k][i];
  }
  return true;
}

void RiccatiRecursion::solve(const PaddedStageData& d, const Vectors& gx, const Vectors& gu, const Vectors& e,
                             Vectors& dx, Vectors& du, Vectors& pi) {
  const auto N = static_cast<std::size_t>(N_);
  const Index nx = nx_, nu = nu_, nxp = nxp_, nup = nup_;
  p_[N].head(nx) = gx[N];
  for (std::size_t k = N; k-- > 0;) {
    // w = p_{k+1} + P_{k+1} e_k, ru = gu + B'w, kff = -Ruu^{-1} ru, p_k = gx + A'w + K'ru.
    w_ = p_[k + 1];
    gemv<Op::Add>(w_.data(), nxp, P_[k + 1].data(), nxp, e[k].data(), nx);
    ru_.head(nu) = gu[k];
    gemv<Op::Add>(ru_.data(), nu, d.Bt[k].data(), nup, w_.data(), nx);
    double* kff = kff_[k].data();
    for (Index i = 0; i < nu; ++i) kff[i] = ru_[i];
    cholesky_solve_negated(L_[k].data(), nup, nu, dinv_[k].data(), kff);
    if (k == 0) break;
    p_[k].head(nx) = gx[k];
    gemv<Op::Add>(p_[k].data(), nx, d.At[k].data(), nxp, w_.data(), nx);
    gemv<Op::Add>(p_[k].data(), nx, Kt_[k].data(), nxp, ru_.data(), nu);
  }
  dx[0].setZero();
  for (std::size_t k = 0; k < N; ++k) {
    du[k] = kff_[k].head(nu);
    if (k > 0) gemv_transposed<Op::Add>(du[k].data(), nu, Kt_[k].data(), nxp, dx[k].data(), nx);
    dx[k + 1] = e[k];
    if (k > 0) gemv<Op::Add>(dx[k + 1].data(), nx, d.A[k].data(), nxp, dx[k].data(), nx);
    gemv<Op::Add>(dx[k + 1].data(), nx, d.B[k].data(), nxp, du[k].data(), nu);
    pi[k] = p_[k + 1].head(nx);
    gemv<Op::Add>(pi[k].data(), nx, P_[k + 1].data(), nxp, dx[k + 1].data(), nx);
  }
}

}  // namespace semiactive::solver::detail
