#include "riccati_recursion.hpp"

#include <cmath>

namespace semiactive::solver::detail {
namespace {

using Eigen::Index;

/// In-place L D L' factorisation of the n x n matrix m (column-major, leading dimension ld): the strict lower
/// triangle gets the unit lower factor L, dinv the reciprocals of D. False if a pivot is not positive (or
/// not finite); pivot and t are scratch of n entries. No square roots: the pivot chain, the latency that
/// bounds this small factorisation, is one division per column instead of a square root and a division.
bool ldl(double* m, Index ld, Index n, double* dinv, double* pivot, double* t) {
  for (Index j = 0; j < n; ++j) {
    double d = m[j + j * ld];
    for (Index l = 0; l < j; ++l) {
      t[l] = m[j + l * ld] * pivot[l];  // L_jl d_l
      d -= m[j + l * ld] * t[l];
    }
    if (!(d > 0.0) || !std::isfinite(d)) return false;
    pivot[j] = d;
    dinv[j] = 1.0 / d;
    for (Index i = j + 1; i < n; ++i) {
      double v = m[i + j * ld];
      for (Index l = 0; l < j; ++l) v -= m[i + l * ld] * t[l];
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
void copy_scaled(Index n, double a, const double* x, double* y) {
  const Packet pa = Eigen::internal::pset1<Packet>(a);
  for (Index i = 0; i < n; i += kPacket)
    Eigen::internal::pstoreu(y + i, Eigen::internal::pmul(pa, Eigen::internal::ploadu<Packet>(x + i)));
}

/// The substitution coefficients of the unit factor L of ldl(): c(j, i) = -L_ji (j > i; nu x nu,
/// column-major), so that with Ruu = L D L'
///   z_j = g_j + sum_{i<j} c(j, i) z_i,  w_j = z_j / d_j     (Z = G L^-T, W = Z D^-1),
///   k_j = -w_j + sum_{i>j} c(i, j) k_i                       (K' = -W L^-1 = -G Ruu^-1),
/// in which every step after the previous column is one FMA.
void substitution_coefficients(const double* L, Index ldl, Index nu, double* c) {
  for (Index i = 0; i < nu; ++i)
    for (Index j = i + 1; j < nu; ++j) c[j + i * nu] = -L[j + i * ldl];
}

/// Z := G L^-T in place of G, W = Z D^-1 and K' = -W L^-1, for MP packets of rows of the NU columns
/// (leading dimension ld), with all the columns in registers and the MP packets interleaved: the
/// substitutions are then chains of FMAs the core overlaps, instead of chains of stores and reloads.
template <int NU, int MP>
void gains_block(double* Zt, double* Wt, double* Kt, Index ld, const double* c, const double* dinv) {
  using Eigen::internal::pmadd;
  using Eigen::internal::pmul;
  using Eigen::internal::pset1;
  Packet y[NU][MP];
  for (int j = 0; j < NU; ++j) {
    for (int p = 0; p < MP; ++p) y[j][p] = Eigen::internal::ploadu<Packet>(Zt + j * ld + p * kPacket);
    for (int i = 0; i < j; ++i) {
      const Packet cji = pset1<Packet>(c[j + i * NU]);
      for (int p = 0; p < MP; ++p) y[j][p] = pmadd(cji, y[i][p], y[j][p]);
    }
    for (int p = 0; p < MP; ++p) Eigen::internal::pstoreu(Zt + j * ld + p * kPacket, y[j][p]);
  }
  for (int j = 0; j < NU; ++j) {
    const Packet d = pset1<Packet>(dinv[j]);
    for (int p = 0; p < MP; ++p) {
      y[j][p] = pmul(y[j][p], d);
      Eigen::internal::pstoreu(Wt + j * ld + p * kPacket, y[j][p]);
    }
  }
  for (int j = NU - 1; j >= 0; --j) {  // y[i] holds k_i for i > j
    for (int p = 0; p < MP; ++p) y[j][p] = Eigen::internal::pnegate(y[j][p]);
    for (int i = NU - 1; i > j; --i) {
      const Packet cij = pset1<Packet>(c[i + j * NU]);
      for (int p = 0; p < MP; ++p) y[j][p] = pmadd(cij, y[i][p], y[j][p]);
    }
    for (int p = 0; p < MP; ++p) Eigen::internal::pstoreu(Kt + j * ld + p * kPacket, y[j][p]);
  }
}

template <int NU>
void gains_in_registers(double* Zt, double* Wt, double* Kt, Index ld, Index mp, const double* c,
                        const double* dinv) {
  // Two packets at once when their 2 NU columns leave room for the coefficients in the registers (with
  // AVX-512's 32 for up to 8 columns, with 16 for up to 6).
  constexpr int pair = 2 * NU + 4 <= kernels::kVectorRegisters ? 2 : 1;
  Index p = 0;
  for (; p + pair <= mp; p += pair) {
    const Index o = p * kPacket;
    gains_block<NU, pair>(Zt + o, Wt + o, Kt + o, ld, c, dinv);
  }
  for (; p < mp; ++p) {
    const Index o = p * kPacket;
    gains_block<NU, 1>(Zt + o, Wt + o, Kt + o, ld, c, dinv);
  }
}

/// The same for any number of columns, column by column through memory.
void gains_by_columns(double* Zt, double* Wt, double* Kt, Index ld, const double* c, const double* dinv,
                      Index nu) {
  for (Index j = 0; j < nu; ++j) {
    double* z = Zt + j * ld;
    for (Index i = 0; i < j; ++i) axpy(ld, c[j + i * nu], Zt + i * ld, z);
    copy_scaled(ld, dinv[j], z, Wt + j * ld);
  }
  for (Index j = nu; j-- > 0;) {
    double* k = Kt + j * ld;
    copy_scaled(ld, -1.0, Wt + j * ld, k);
    for (Index i = j + 1; i < nu; ++i) axpy(ld, c[i + j * nu], Kt + i * ld, k);
  }
}

/// Z := G L^-T in place of G, W = Z D^-1, K' = -W L^-1: in registers up to 8 columns, else column by column.
void gains(double* Zt, double* Wt, double* Kt, Index ld, Index mp, const double* c, const double* dinv,
           Index nu) {
  switch (nu) {
    case 1:
      return gains_in_registers<1>(Zt, Wt, Kt, ld, mp, c, dinv);
    case 2:
      return gains_in_registers<2>(Zt, Wt, Kt, ld, mp, c, dinv);
    case 3:
      return gains_in_registers<3>(Zt, Wt, Kt, ld, mp, c, dinv);
    case 4:
      return gains_in_registers<4>(Zt, Wt, Kt, ld, mp, c, dinv);
    case 5:
      return gains_in_registers<5>(Zt, Wt, Kt, ld, mp, c, dinv);
    case 6:
      return gains_in_registers<6>(Zt, Wt, Kt, ld, mp, c, dinv);
    case 7:
      return gains_in_registers<7>(Zt, Wt, Kt, ld, mp, c, dinv);
    case 8:
      return gains_in_registers<8>(Zt, Wt, Kt, ld, mp, c, dinv);
    default:
      return gains_by_columns(Zt, Wt, Kt, ld, c, dinv, nu);
  }
}

/// v := -Ruu^-1 v with the factors of ldl() (coefficients c): forward with the unit L, scale by D^-1,
/// backward with L'; each entry's sum runs with the newest term last, so the entries' chains overlap.
void substitute_negated(const double* c, const double* dinv, Index n, double* v) {
  for (Index j = 0; j < n; ++j) {
    double s = v[j];
    for (Index i = 0; i < j; ++i) s += c[j + i * n] * v[i];
    v[j] = s;
  }
  for (Index j = 0; j < n; ++j) v[j] *= dinv[j];
  for (Index j = n; j-- > 0;) {
    double s = -v[j];
    for (Index i = n - 1; i > j; --i) s += c[i + j * n] * v[i];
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
      coefficients_(N, Eigen::MatrixXd::Zero(nu, nu)),
      pivot_(Eigen::VectorXd::Zero(nu)),
      row_scratch_(Eigen::VectorXd::Zero(nu)),
      Kt_(N, Eigen::MatrixXd::Zero(nxp_, nu)),
      p_(N + 1, Eigen::VectorXd::Zero(nxp_)),
      kff_(N, Eigen::VectorXd::Zero(nup_)),
      shift_(Eigen::VectorXd::Zero(N)),
      PA_(Eigen::MatrixXd::Zero(nxp_, nx)),
      PB_(Eigen::MatrixXd::Zero(nxp_, nu)),
      Zt_(Eigen::MatrixXd::Zero(nxp_, nu)),
      Wt_(Eigen::MatrixXd::Zero(nxp_, nu)),
      w_(Eigen::VectorXd::Zero(nxp_)),
      ru_(Eigen::VectorXd::Zero(nup_)) {}

bool RiccatiRecursion::factor(const PaddedStageData& d, const Vectors& sx, const Vectors& su,
                              double regularisation, const StageHessianTerms* terms) {
  const auto N = static_cast<std::size_t>(N_);
  const Index nx = nx_, nu = nu_, nxp = nxp_, nup = nup_;
  const Index mpx = nxp / kPacket, mpu = nup / kPacket;
  P_[N] = d.Q[N];
  for (Index i = 0; i < nx; ++i) P_[N](i, i) += sx[N][i];
  if (terms && terms->active[N]) P_[N] += terms->Q[N];
  for (std::size_t k = N; k-- > 0;) {
    const bool extra = terms && terms->active[k];
    const double* P = P_[k + 1].data();  // symmetric: P B = P' B
    gemm<Op::set>(PB_.data(), nxp, P, nxp, d.B[k].data(), 1, nxp, mpx, nx, nu);
    Eigen::MatrixXd& L = L_;
    gemm<Op::add>(L.data(), d.R[k].data(), nup, d.Bt[k].data(), nup, PB_.data(), 1, nxp, mpu, nx, nu);
    for (Index i = 0; i < nu; ++i) L(i, i) += su[k][i];
    if (extra) L += terms->R[k];
    shift_[static_cast<Index>(k)] = 0.0;
    if (regularisation > 0) {
      shift_[static_cast<Index>(k)] = regularisation * (1.0 + L.diagonal().cwiseAbs().maxCoeff());
      L.diagonal().array() += shift_[static_cast<Index>(k)];
    }
    if (!ldl(L.data(), nup, nu, dinv_[k].data(), pivot_.data(), row_scratch_.data())) return false;
    const double *c = coefficients_[k].data(), *dinv = dinv_[k].data();
    substitution_coefficients(L.data(), nup, nu, coefficients_[k].data());
    if (k == 0) break;  // x_0 is fixed: neither K_0 nor P_0 is needed
    // G = S' + A'PB; Z = G L^-T, W = Z D^-1, K' = -W L^-1 (= -G Ruu^-1).
    gemm<Op::add>(Zt_.data(), d.St[k].data(), nxp, d.At[k].data(), nxp, PB_.data(), 1, nxp, mpx, nx, nu);
    if (extra) Zt_ += terms->St[k];
    gains(Zt_.data(), Wt_.data(), Kt_[k].data(), nxp, mpx, c, dinv, nu);
    // P_k = Q + sx + A'(PA) - G Ruu^-1 G' (= W Z'), both triangles (cheaper than computing one and mirroring
    // it; P_k is then symmetric to rounding only, which the products above do not mind).
    gemm<Op::set>(PA_.data(), nxp, P, nxp, d.A[k].data(), 1, nxp, mpx, nx, nx);
    Eigen::MatrixXd& Pk = P_[k];
    gemm<Op::add>(Pk.data(), d.Q[k].data(), nxp, d.At[k].data(), nxp, PA_.data(), 1, nxp, mpx, nx, nx);
    gemm<Op::sub>(Pk.data(), nxp, Wt_.data(), nxp, Zt_.data(), nxp, 1, mpx, nu, nx);
    for (Index i = 0; i < nx; ++i) Pk(i, i) += sx[k][i];
    if (extra) Pk += terms->Q[k];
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
    gemv<Op::add>(w_.data(), nxp, P_[k + 1].data(), nxp, e[k].data(), nx);
    ru_.head(nu) = gu[k];
    gemv<Op::add>(ru_.data(), nu, d.Bt[k].data(), nup, w_.data(), nx);
    double* kff = kff_[k].data();  // kff = -Ruu^-1 ru
    for (Index i = 0; i < nu; ++i) kff[i] = ru_[i];
    substitute_negated(coefficients_[k].data(), dinv_[k].data(), nu, kff);
    if (k == 0) break;
    p_[k].head(nx) = gx[k];
    gemv<Op::add>(p_[k].data(), nx, d.At[k].data(), nxp, w_.data(), nx);
    gemv<Op::add>(p_[k].data(), nx, Kt_[k].data(), nxp, ru_.data(), nu);
  }
  dx[0].setZero();
  for (std::size_t k = 0; k < N; ++k) {
    du[k] = kff_[k].head(nu);
    if (k > 0) gemv_transposed<Op::add>(du[k].data(), nu, Kt_[k].data(), nxp, dx[k].data(), nx);
    dx[k + 1] = e[k];
    if (k > 0) gemv<Op::add>(dx[k + 1].data(), nx, d.A[k].data(), nxp, dx[k].data(), nx);
    gemv<Op::add>(dx[k + 1].data(), nx, d.B[k].data(), nxp, du[k].data(), nu);
    pi[k] = p_[k + 1].head(nx);
    gemv<Op::add>(pi[k].data(), nx, P_[k + 1].data(), nxp, dx[k + 1].data(), nx);
  }
}

}  // namespace semiactive::solver::detail
