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

/// The substitution coefficients of the factor L of cholesky() (nu x nu, column-major, leading dimension nu):
/// forward f(j, i) = -L_ji / L_jj and backward b(i, j) = -L_ij / L_jj (i > j), so that
///   y_j = g_j / L_jj + sum_{i<j} f(j, i) y_i      (Y' L' = G),
///   k_j = -y_j / L_jj + sum_{i>j} b(i, j) k_i     (K' L = -Y'),
/// in which every step after the previous column is one FMA.
void substitution_coefficients(const double* L, Index ldl, const double* dinv, Index nu, double* f,
                               double* b) {
  for (Index i = 0; i < nu; ++i)
    for (Index j = i + 1; j < nu; ++j) {
      f[j + i * nu] = -L[j + i * ldl] * dinv[j];
      b[j + i * nu] = -L[j + i * ldl] * dinv[i];
    }
}

/// Y' := G L^-T in place of G and K' = -Y' L^-1, for MP packets of rows of the NU columns (leading dimension
/// ld), with all the columns in registers and the MP packets interleaved: the substitutions are then chains
/// of FMAs the core overlaps, instead of chains of stores and reloads through memory.
template <int NU, int MP>
void gains_block(double* Yt, double* Kt, Index ld, const double* f, const double* b, const double* dinv) {
  using Eigen::internal::pmadd;
  using Eigen::internal::pmul;
  using Eigen::internal::pset1;
  Packet y[NU][MP];
  for (int j = 0; j < NU; ++j) {
    const Packet d = pset1<Packet>(dinv[j]);
    for (int p = 0; p < MP; ++p)
      y[j][p] = pmul(Eigen::internal::ploadu<Packet>(Yt + j * ld + p * kPacket), d);
    for (int i = 0; i < j; ++i) {
      const Packet c = pset1<Packet>(f[j + i * NU]);
      for (int p = 0; p < MP; ++p) y[j][p] = pmadd(c, y[i][p], y[j][p]);
    }
    for (int p = 0; p < MP; ++p) Eigen::internal::pstoreu(Yt + j * ld + p * kPacket, y[j][p]);
  }
  for (int j = NU - 1; j >= 0; --j) {  // y[i] holds k_i for i > j
    const Packet d = pset1<Packet>(-dinv[j]);
    for (int p = 0; p < MP; ++p) y[j][p] = pmul(y[j][p], d);
    for (int i = NU - 1; i > j; --i) {
      const Packet c = pset1<Packet>(b[i + j * NU]);
      for (int p = 0; p < MP; ++p) y[j][p] = pmadd(c, y[i][p], y[j][p]);
    }
    for (int p = 0; p < MP; ++p) Eigen::internal::pstoreu(Kt + j * ld + p * kPacket, y[j][p]);
  }
}

template <int NU>
void gains_in_registers(double* Yt, double* Kt, Index ld, Index mp, const double* f, const double* b,
                        const double* dinv) {
  constexpr int pair = NU <= 8 ? 2 : 1;  // two packets of up to 8 columns fit the registers
  Index p = 0;
  for (; p + pair <= mp; p += pair) {
    const Index o = p * kPacket;
    gains_block<NU, pair>(Yt + o, Kt + o, ld, f, b, dinv);
  }
  for (; p < mp; ++p) {
    const Index o = p * kPacket;
    gains_block<NU, 1>(Yt + o, Kt + o, ld, f, b, dinv);
  }
}

/// The same for any number of columns, column by column through memory.
void gains_by_columns(double* Yt, double* Kt, Index ld, const double* f, const double* b, const double* dinv,
                      Index nu) {
  for (Index j = 0; j < nu; ++j) {
    double* y = Yt + j * ld;
    scale(ld, dinv[j], y);
    for (Index i = 0; i < j; ++i) axpy(ld, f[j + i * nu], Yt + i * ld, y);
  }
  for (Index j = nu; j-- > 0;) {
    double* c = Kt + j * ld;
    copy_scaled(ld, -dinv[j], Yt + j * ld, c);
    for (Index i = j + 1; i < nu; ++i) axpy(ld, b[i + j * nu], Kt + i * ld, c);
  }
}

/// Y' := G L^-T in place of G and K' = -Y' L^-1: in registers up to 8 columns, else column by column.
void gains(double* Yt, double* Kt, Index ld, Index mp, const double* f, const double* b, const double* dinv,
           Index nu) {
  switch (nu) {
    case 1:
      return gains_in_registers<1>(Yt, Kt, ld, mp, f, b, dinv);
    case 2:
      return gains_in_registers<2>(Yt, Kt, ld, mp, f, b, dinv);
    case 3:
      return gains_in_registers<3>(Yt, Kt, ld, mp, f, b, dinv);
    case 4:
      return gains_in_registers<4>(Yt, Kt, ld, mp, f, b, dinv);
    case 5:
      return gains_in_registers<5>(Yt, Kt, ld, mp, f, b, dinv);
    case 6:
      return gains_in_registers<6>(Yt, Kt, ld, mp, f, b, dinv);
    case 7:
      return gains_in_registers<7>(Yt, Kt, ld, mp, f, b, dinv);
    case 8:
      return gains_in_registers<8>(Yt, Kt, ld, mp, f, b, dinv);
    default:
      return gains_by_columns(Yt, Kt, ld, f, b, dinv, nu);
  }
}

/// v := -(L L')^-1 v with the substitution coefficients of L: each entry's sum runs with the newest term
/// last, so the entries' chains overlap.
void substitute_negated(const double* f, const double* b, const double* dinv, Index n, double* v) {
  for (Index j = 0; j < n; ++j) {
    double s = v[j] * dinv[j];
    for (Index i = 0; i < j; ++i) s += f[j + i * n] * v[i];
    v[j] = s;
  }
  for (Index j = n; j-- > 0;) {
    double s = -v[j] * dinv[j];
    for (Index i = n - 1; i > j; --i) s += b[i + j * n] * v[i];
    v[j] = s;
  }
}

}  // namespace

RiccatiRecursion::RiccatiRecursion(Eigen::Index N, Eigen::Index nx, Eigen::Index nu)
    : N_(N),
      nx_(nx),
      nu_(nu),
      nxp_(padded(nx)),
      nup_(padded(nu)),
      P_(N + 1, Eigen::MatrixXd::Zero(nxp_, nx)),
      L_(Eigen::MatrixXd::Zero(nup_, nu)),
      dinv_(N, Eigen::VectorXd::Zero(nu)),
      forward_(N, Eigen::MatrixXd::Zero(nu, nu)),
      backward_(N, Eigen::MatrixXd::Zero(nu, nu)),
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
    Eigen::MatrixXd& L = L_;
    gemm<Op::Add>(L.data(), d.R[k].data(), nup, d.Bt[k].data(), nup, PB_.data(), 1, nxp, mpu, nx, nu);
    for (Index i = 0; i < nu; ++i) L(i, i) += su[k][i];
    shift_[static_cast<Index>(k)] = 0.0;
    if (regularisation > 0) {
      shift_[static_cast<Index>(k)] = regularisation * (1.0 + L.diagonal().cwiseAbs().maxCoeff());
      L.diagonal().array() += shift_[static_cast<Index>(k)];
    }
    if (!cholesky(L.data(), nup, nu, dinv_[k].data())) return false;
    const double *f = forward_[k].data(), *b = backward_[k].data(), *dinv = dinv_[k].data();
    substitution_coefficients(L.data(), nup, dinv, nu, forward_[k].data(), backward_[k].data());
    if (k == 0) break;  // x_0 is fixed: neither K_0 nor P_0 is needed
    // Y' = (S' + A'PB) L^-T, K' = -Y' L^-1.
    gemm<Op::Add>(Yt_.data(), d.St[k].data(), nxp, d.At[k].data(), nxp, PB_.data(), 1, nxp, mpx, nx, nu);
    gains(Yt_.data(), Kt_[k].data(), nxp, mpx, f, b, dinv, nu);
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
    double* kff = kff_[k].data();  // kff = -Ruu^-1 ru
    for (Index i = 0; i < nu; ++i) kff[i] = ru_[i];
    substitute_negated(forward_[k].data(), backward_[k].data(), dinv_[k].data(), nu, kff);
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
