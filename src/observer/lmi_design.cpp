// The H2 / D-stability LMIs of the observer, solved by CSDP (Debian libsdp-dev).
//
// CSDP solves  max tr(C X)  s.t.  tr(A_i X) = a_i,  X >= 0,  and its dual
//              min a' y     s.t.  Z = sum_i y_i A_i - C >= 0.
// An LMI F(v) = F_0 + sum_i v_i F_i >= margin I in the decision variables v = (P, Y, R) is exactly the
// dual with y = v, A_i = F_i, C = margin I - F_0 and a = the cost vector (trace R).
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

extern "C" {
#include <csdp/declarations.h>
}

#include "semiactive/observer/observer_design.hpp"

namespace semiactive::observer {

namespace {

using OutputMatrix = Eigen::Matrix<double, kOutputs, kOutputs>;
constexpr int n = kAugmentedStates;
constexpr int p = kOutputs;

/// The decision variables: P (n(n+1)/2), Y (n p), R (p(p+1)/2).
constexpr int kPVars = n * (n + 1) / 2;
constexpr int kYVars = n * p;
constexpr int kRVars = p * (p + 1) / 2;
constexpr int kVars = kPVars + kYVars + kRVars;

struct Variables {
  AugmentedMatrix P = AugmentedMatrix::Zero();
  GainMatrix Y = GainMatrix::Zero();
  OutputMatrix R = OutputMatrix::Zero();
};

Variables unpack(const Eigen::VectorXd& v) {
  Variables x;
  int k = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i <= j; ++i, ++k) x.P(i, j) = x.P(j, i) = v(k);
  for (int j = 0; j < p; ++j)
    for (int i = 0; i < n; ++i, ++k) x.Y(i, j) = v(k);
  for (int j = 0; j < p; ++j)
    for (int i = 0; i <= j; ++i, ++k) x.R(i, j) = x.R(j, i) = v(k);
  return x;
}

/// The model instances the LMIs are written at: the damping vertices, or the nominal model.
int vertex_count(const ScaledModel& s) {
  return s.A_vertices.empty() ? 1 : static_cast<int>(s.A_vertices.size());
}

/// The LMI blocks at (P, Y, R): for each vertex the disk and H2 blocks, then the R block;
/// `with_constant` false gives the linear part only.
std::vector<Eigen::MatrixXd> blocks(const ScaledModel& s, double mu, double radius, const Variables& x,
                                    bool with_constant) {
  const int vertices = vertex_count(s);
  std::vector<Eigen::MatrixXd> b(static_cast<std::size_t>(2 * vertices + 1));
  for (int v = 0; v < vertices; ++v) {
    const AugmentedMatrix& A = s.A_vertices.empty() ? s.A : s.A_vertices[static_cast<std::size_t>(v)];
    const AugmentedOutputMatrix& C = s.C_vertices.empty() ? s.C : s.C_vertices[static_cast<std::size_t>(v)];
    const AugmentedMatrix N = x.P * A - x.Y * C;
    const AugmentedMatrix Nd = (N - mu * x.P) / radius;
    Eigen::MatrixXd& disk = b[static_cast<std::size_t>(2 * v)];
    disk.resize(2 * n, 2 * n);
    disk << x.P, Nd.transpose(), Nd, x.P;
    Eigen::MatrixXd& h2 = b[static_cast<std::size_t>(2 * v + 1)];
    h2.resize(2 * n, 2 * n);
    h2 << x.P, N.transpose(), N, x.P;
    if (with_constant) h2.topLeftCorner<n, n>() -= AugmentedMatrix::Identity();
  }
  Eigen::MatrixXd& r = b.back();
  r.resize(p + n, p + n);
  r << x.R, x.Y.transpose(), x.Y, x.P;
  return b;
}

const char* csdp_meaning(int code) {
  switch (code) {
    case 0:
      return "success";
    case 1:
      return "primal infeasible";
    case 2:
      return "dual infeasible (the LMIs have no solution)";
    case 3:
      return "partial success (full accuracy not reached)";
    case 4:
      return "maximum iterations reached";
    case 5:
      return "stuck at the edge of primal feasibility";
    case 6:
      return "stuck at the edge of dual infeasibility";
    case 7:
      return "lack of progress";
    case 8:
      return "X, Z or O singular";
    case 9:
      return "NaN or Inf detected";
    default:
      return "unknown return code";
  }
}

template <typename T>
T* c_alloc(std::size_t count) {
  void* m = std::calloc(count, sizeof(T));
  if (m == nullptr) throw std::bad_alloc();
  return static_cast<T*>(m);
}

/// CSDP prints its iterations on stdout; the library keeps stdout clean by sending them to /dev/null
/// for the duration of the solve (not thread-safe, like CSDP itself).
class SilenceStdout {
 public:
  SilenceStdout() {
    std::fflush(stdout);
    saved_ = ::dup(STDOUT_FILENO);
    const int null = ::open("/dev/null", O_WRONLY);
    if (saved_ >= 0 && null >= 0) ::dup2(null, STDOUT_FILENO);
    if (null >= 0) ::close(null);
  }
  ~SilenceStdout() {
    std::fflush(stdout);
    if (saved_ >= 0) {
      ::dup2(saved_, STDOUT_FILENO);
      ::close(saved_);
    }
  }
  SilenceStdout(const SilenceStdout&) = delete;
  SilenceStdout& operator=(const SilenceStdout&) = delete;

 private:
  int saved_ = -1;
};

}  // namespace

Eigen::Vector3d lmi_min_eigenvalues(const ScaledModel& scaled, double mu, double radius,
                                    const AugmentedMatrix& P, const GainMatrix& Y, const OutputMatrix& R) {
  Variables x{P, Y, R};
  const auto b = blocks(scaled, mu, radius, x, true);
  Eigen::Vector3d m = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < b.size(); ++i) {
    const int kind = i + 1 == b.size() ? 2 : static_cast<int>(i % 2);
    m(kind) =
        std::min(m(kind), Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(b[i]).eigenvalues().minCoeff());
  }
  return m;
}

LmiSolution solve_h2_lmi(const ScaledModel& scaled, const DesignSettings& settings) {
  const double mu = settings.mu, radius = settings.radius, margin = settings.lmi_margin;
  // F_0 (the constant part) and F_i = F(e_i) - F_0 for each variable.
  const std::vector<Eigen::MatrixXd> F0 = blocks(scaled, mu, radius, Variables{}, true);
  const int nblocks = static_cast<int>(F0.size());
  int total = 0;
  for (const auto& b : F0) total += static_cast<int>(b.rows());

  blockmatrix C{};
  C.nblocks = nblocks;
  C.blocks = c_alloc<blockrec>(static_cast<std::size_t>(nblocks) + 1);
  for (int b = 1; b <= nblocks; ++b) {
    const Eigen::MatrixXd& f0 = F0[static_cast<std::size_t>(b - 1)];
    const int size = static_cast<int>(f0.rows());
    C.blocks[b].blockcategory = MATRIX;
    C.blocks[b].blocksize = size;
    C.blocks[b].data.mat = c_alloc<double>(static_cast<std::size_t>(size) * size);
    for (int j = 0; j < size; ++j)
      for (int i = 0; i < size; ++i)
        C.blocks[b].data.mat[j * size + i] = (i == j ? margin : 0.0) - f0(i, j);  // Fortran order
  }

  double* a = c_alloc<double>(kVars + 1);
  constraintmatrix* constraints = c_alloc<constraintmatrix>(kVars + 1);
  for (int k = 1; k <= kVars; ++k) {
    Eigen::VectorXd e = Eigen::VectorXd::Zero(kVars);
    e(k - 1) = 1.0;
    const Variables x = unpack(e);
    a[k] = x.R.trace() - 0.0;  // the objective: trace(R)
    const std::vector<Eigen::MatrixXd> Fk = blocks(scaled, mu, radius, x, false);
    constraints[k].blocks = nullptr;
    for (int b = nblocks; b >= 1; --b) {  // prepend: the list ends in increasing block order
      const Eigen::MatrixXd& f = Fk[static_cast<std::size_t>(b - 1)];
      const int size = static_cast<int>(f.rows());
      int count = 0;
      for (int j = 0; j < size; ++j)
        for (int i = 0; i <= j; ++i)
          if (f(i, j) != 0.0) ++count;
      if (count == 0) continue;
      sparseblock* block = c_alloc<sparseblock>(1);
      block->blocknum = b;
      block->blocksize = size;
      block->constraintnum = k;
      block->numentries = count;
      block->issparse = 1;
      block->entries = c_alloc<double>(static_cast<std::size_t>(count) + 1);
      block->iindices = c_alloc<int>(static_cast<std::size_t>(count) + 1);
      block->jindices = c_alloc<int>(static_cast<std::size_t>(count) + 1);
      int e_index = 1;
      for (int j = 0; j < size; ++j)
        for (int i = 0; i <= j; ++i)
          if (f(i, j) != 0.0) {
            block->iindices[e_index] = i + 1;
            block->jindices[e_index] = j + 1;
            block->entries[e_index] = f(i, j);
            ++e_index;
          }
      block->next = constraints[k].blocks;
      block->nextbyblock = nullptr;
      constraints[k].blocks = block;
    }
  }

  blockmatrix X{}, Z{};
  double* y = nullptr;
  double pobj = 0.0, dobj = 0.0;
  int code = -1;
  const auto start = std::chrono::steady_clock::now();
  {
    SilenceStdout quiet;
    initsoln(total, kVars, C, a, constraints, &X, &y, &Z);
    code = easy_sdp(total, kVars, C, a, constraints, 0.0, &X, &y, &Z, &pobj, &dobj);
  }

  LmiSolution solution;
  solution.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  solution.vertices = vertex_count(scaled);
  solution.csdp_code = code;
  solution.status = "CSDP: " + std::string(csdp_meaning(code)) + " (" + std::to_string(code) + ")";
  solution.primal_objective = pobj;
  solution.dual_objective = dobj;
  Eigen::VectorXd v(kVars);
  for (int k = 0; k < kVars; ++k) v(k) = y[k + 1];
  free_prob(total, kVars, C, a, constraints, X, y, Z);

  const Variables x = unpack(v);
  solution.P = x.P;
  solution.Y = x.Y;
  solution.R = x.R;
  solution.gamma = std::sqrt(std::max(0.0, x.R.trace()));
  if (x.P.allFinite() && x.Y.allFinite())
    solution.L_scaled = x.P.ldlt().solve(x.Y);
  else
    solution.L_scaled.setConstant(std::nan(""));
  solution.min_eigenvalues = lmi_min_eigenvalues(scaled, mu, radius, x.P, x.Y, x.R);
  return solution;
}

}  // namespace semiactive::observer
