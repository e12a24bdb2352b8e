#pragma once
/// Internal: small dense kernels on padded column-major blocks (the Riccati recursion and the residuals).
///
/// A padded block stores an r x c matrix column-major in an Eigen::MatrixXd of padded(r) x c: every column
/// starts on a SIMD packet boundary and the padding rows are zero. Products of such blocks then need no
/// remainder loops: the kernels work on whole packets of rows, the padding rows of a product are zero
/// again (0 * finite = 0), and only the inner dimension (the logical size) is looped over.
///
/// The kernels are register-blocked (MP packets of rows x JB columns of accumulators, both compile-time);
/// any size is handled by splitting the rows into chunks of at most kMaxPackets packets and dispatching
/// on the chunk's packet count, so there is no size-specific code path. Nothing allocates.
#include <algorithm>

#include <Eigen/Core>

namespace semiactive::solver::detail {

using Packet = Eigen::internal::packet_traits<double>::type;
inline constexpr Eigen::Index kPacket = static_cast<Eigen::Index>(sizeof(Packet) / sizeof(double));
inline constexpr int kMaxPackets = 8;

/// n rounded up to a whole number of packets.
constexpr Eigen::Index padded(Eigen::Index n) {
  return (n + kPacket - 1) / kPacket * kPacket;
}

enum class Op { set, add, sub };

namespace kernels {

using Eigen::Index;
using Eigen::internal::padd;
using Eigen::internal::pmadd;
using Eigen::internal::pset1;
using Eigen::internal::psub;

/// c = v (set), c0 + v (add) or c0 - v (sub); c0 may be c.
template <Op op>
inline void store(double* c, const double* c0, const Packet& v) {
  if constexpr (op == Op::set)
    Eigen::internal::pstoreu(c, v);
  else if constexpr (op == Op::add)
    Eigen::internal::pstoreu(c, padd(Eigen::internal::ploadu<Packet>(c0), v));
  else
    Eigen::internal::pstoreu(c, psub(Eigen::internal::ploadu<Packet>(c0), v));
}
template <Op op>
inline void store(double* c, const Packet& v) {
  store<op>(c, c, v);
}

/// C(0 : MP packets, 0 : JB) = C0 op X(0 : MP packets, 0 : K) * Y(0 : K, 0 : JB), Y(l, j) = y[l * yr + j *
/// yc]; C0 has the leading dimension of C (and may be C).
template <int MP, int JB, Op op>
inline void gemm_block(double* C, const double* C0, Index ldc, const double* X, Index ldx, const double* Y,
                       Index yr, Index yc, Index K) {
  Packet acc[JB][MP];
  for (int j = 0; j < JB; ++j)
    for (int p = 0; p < MP; ++p) acc[j][p] = pset1<Packet>(0.0);
  for (Index l = 0; l < K; ++l) {
    const double* xl = X + l * ldx;
    Packet x[MP];
    for (int p = 0; p < MP; ++p) x[p] = Eigen::internal::ploadu<Packet>(xl + p * kPacket);
    for (int j = 0; j < JB; ++j) {
      const Packet b = pset1<Packet>(Y[l * yr + j * yc]);
      for (int p = 0; p < MP; ++p) acc[j][p] = pmadd(x[p], b, acc[j][p]);
    }
  }
  for (int j = 0; j < JB; ++j)
    for (int p = 0; p < MP; ++p) store<op>(C + j * ldc + p * kPacket, C0 + j * ldc + p * kPacket, acc[j][p]);
}

/// Vector registers: 32 with AVX-512, 16 with AVX2 (and SSE on x86-64).
#ifdef EIGEN_VECTORIZE_AVX512
inline constexpr int kVectorRegisters = 32;
#else
inline constexpr int kVectorRegisters = 16;
#endif

/// Columns per block: as many as keep MP x JB accumulators, MP loads and a broadcast in the registers
/// (at most 4 columns with 16 registers, 8 with 32).
constexpr int columns_per_block(int mp) {
  return std::clamp((kVectorRegisters - 4) / mp, 1, kVectorRegisters / 4);
}

/// One block of w columns (1 <= w <= JBMAX): the width as a compile-time constant.
template <int MP, int JBMAX, Op op>
inline void gemm_columns(Index w, double* C, const double* C0, Index ldc, const double* X, Index ldx,
                         const double* Y, Index yr, Index yc, Index K) {
  if constexpr (JBMAX > 1) {
    if (w < JBMAX) return gemm_columns<MP, JBMAX - 1, op>(w, C, C0, ldc, X, ldx, Y, yr, yc, K);
  }
  gemm_block<MP, JBMAX, op>(C, C0, ldc, X, ldx, Y, yr, yc, K);
}

/// The N columns in blocks of equal width (at most columns_per_block): 18 columns as 6 + 6 + 6 and 14 as
/// 7 + 7 rather than 8 + 8 + 1 + 1 and 8 + 1 x 6, since a narrow block loads X as often as a wide one.
template <int MP, Op op>
inline void gemm_panel(double* C, const double* C0, Index ldc, const double* X, Index ldx, const double* Y,
                       Index yr, Index yc, Index K, Index N) {
  constexpr int JB = columns_per_block(MP);
  const Index blocks = (N + JB - 1) / JB;
  const Index width = blocks > 0 ? (N + blocks - 1) / blocks : 0;
  for (Index j = 0; j < N; j += width)
    gemm_columns<MP, JB, op>(std::min(width, N - j), C + j * ldc, C0 + j * ldc, ldc, X, ldx, Y + j * yc, yr,
                             yc, K);
}

template <Op op>
inline void gemm_rows(double* C, const double* C0, Index ldc, const double* X, Index ldx, const double* Y,
                      Index yr, Index yc, Index mp, Index K, Index N) {
  while (mp > 0) {
    const int m = static_cast<int>(std::min<Index>(mp, kMaxPackets));
    switch (m) {
      case 1:
        gemm_panel<1, op>(C, C0, ldc, X, ldx, Y, yr, yc, K, N);
        break;
      case 2:
        gemm_panel<2, op>(C, C0, ldc, X, ldx, Y, yr, yc, K, N);
        break;
      case 3:
        gemm_panel<3, op>(C, C0, ldc, X, ldx, Y, yr, yc, K, N);
        break;
      case 4:
        gemm_panel<4, op>(C, C0, ldc, X, ldx, Y, yr, yc, K, N);
        break;
      case 5:
        gemm_panel<5, op>(C, C0, ldc, X, ldx, Y, yr, yc, K, N);
        break;
      case 6:
        gemm_panel<6, op>(C, C0, ldc, X, ldx, Y, yr, yc, K, N);
        break;
      case 7:
        gemm_panel<7, op>(C, C0, ldc, X, ldx, Y, yr, yc, K, N);
        break;
      default:
        gemm_panel<8, op>(C, C0, ldc, X, ldx, Y, yr, yc, K, N);
        break;
    }
    C += m * kPacket;
    C0 += m * kPacket;
    X += m * kPacket;
    mp -= m;
  }
}

/// y(0 : rows) op= X(0 : MP packets, 0 : K) * x(0 : K); the last partial packet is stored element-wise.
template <int MP, Op op>
inline void gemv_block(double* y, Index rows, const double* X, Index ldx, const double* x, Index K) {
  Packet acc[MP];
  for (int p = 0; p < MP; ++p) acc[p] = pset1<Packet>(0.0);
  for (Index l = 0; l < K; ++l) {
    const Packet b = pset1<Packet>(x[l]);
    const double* xl = X + l * ldx;
    for (int p = 0; p < MP; ++p) acc[p] = pmadd(Eigen::internal::ploadu<Packet>(xl + p * kPacket), b, acc[p]);
  }
  for (int p = 0; p < MP; ++p) {
    const Index r = rows - p * kPacket;
    if (r >= kPacket) {
      store<op>(y + p * kPacket, acc[p]);
    } else {
      alignas(64) double t[kPacket];
      Eigen::internal::pstoreu(t, acc[p]);
      for (Index i = 0; i < r; ++i) {
        if constexpr (op == Op::set)
          y[p * kPacket + i] = t[i];
        else if constexpr (op == Op::add)
          y[p * kPacket + i] += t[i];
        else
          y[p * kPacket + i] -= t[i];
      }
    }
  }
}

}  // namespace kernels

/// C op= X Y for padded blocks: X has mp packets of rows and K columns, Y(l, j) = y[l * yr + j * yc]
/// (yr = 1, yc = ld for a column-major Y; yr = ld, yc = 1 for the transpose of one), C has N columns.
template <Op op>
inline void gemm(double* C, Eigen::Index ldc, const double* X, Eigen::Index ldx, const double* Y,
                 Eigen::Index yr, Eigen::Index yc, Eigen::Index mp, Eigen::Index K, Eigen::Index N) {
  kernels::gemm_rows<op>(C, C, ldc, X, ldx, Y, yr, yc, mp, K, N);
}

/// C = C0 op X Y (op add or sub), C0 a block with the leading dimension of C: saves copying C0 into C first.
template <Op op>
inline void gemm(double* C, const double* C0, Eigen::Index ldc, const double* X, Eigen::Index ldx,
                 const double* Y, Eigen::Index yr, Eigen::Index yc, Eigen::Index mp, Eigen::Index K,
                 Eigen::Index N) {
  kernels::gemm_rows<op>(C, C0, ldc, X, ldx, Y, yr, yc, mp, K, N);
}

/// y(0 : rows) op= X x, X a padded block of padded(rows) x K.
template <Op op>
inline void gemv(double* y, Eigen::Index rows, const double* X, Eigen::Index ldx, const double* x,
                 Eigen::Index K) {
  using namespace kernels;
  while (rows > 0) {
    const Eigen::Index mp = std::min<Eigen::Index>((rows + kPacket - 1) / kPacket, kMaxPackets);
    switch (mp) {
      case 1:
        gemv_block<1, op>(y, rows, X, ldx, x, K);
        break;
      case 2:
        gemv_block<2, op>(y, rows, X, ldx, x, K);
        break;
      case 3:
        gemv_block<3, op>(y, rows, X, ldx, x, K);
        break;
      case 4:
        gemv_block<4, op>(y, rows, X, ldx, x, K);
        break;
      case 5:
        gemv_block<5, op>(y, rows, X, ldx, x, K);
        break;
      case 6:
        gemv_block<6, op>(y, rows, X, ldx, x, K);
        break;
      case 7:
        gemv_block<7, op>(y, rows, X, ldx, x, K);
        break;
      default:
        gemv_block<8, op>(y, rows, X, ldx, x, K);
        break;
    }
    y += mp * kPacket;
    X += mp * kPacket;
    rows -= mp * kPacket;
  }
}

/// y(0 : n) op= X' x: dot products of the n columns of the padded block X (leading dimension ldx) with the
/// K-vector x, which need not be padded (its tail is done element-wise). Saves storing a transposed copy.
template <Op op>
inline void gemv_transposed(double* y, Eigen::Index n, const double* X, Eigen::Index ldx, const double* x,
                            Eigen::Index K) {
  using Eigen::internal::ploadu;
  using Eigen::internal::pmadd;
  const Eigen::Index whole = K / kPacket * kPacket;
  for (Eigen::Index j = 0; j < n; ++j) {
    const double* c = X + j * ldx;
    Packet acc = Eigen::internal::pset1<Packet>(0.0);
    for (Eigen::Index i = 0; i < whole; i += kPacket)
      acc = pmadd(ploadu<Packet>(c + i), ploadu<Packet>(x + i), acc);
    double v = Eigen::internal::predux(acc);
    for (Eigen::Index i = whole; i < K; ++i) v += c[i] * x[i];
    if constexpr (op == Op::set)
      y[j] = v;
    else if constexpr (op == Op::add)
      y[j] += v;
    else
      y[j] -= v;
  }
}

/// Copy the r x c matrix m into the padded block p (padded(r) x c; padding rows left as they are: zero).
template <typename Derived>
inline void copy_padded(Eigen::MatrixXd& p, const Eigen::MatrixBase<Derived>& m) {
  p.topRows(m.rows()) = m;
}

}  // namespace semiactive::solver::detail
