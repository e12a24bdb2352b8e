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

#if SEMIACTIVE_WITH_CSDP
extern "C" {
#include <csdp/declarations.h>
}
#endif

#include "semiactive/observer_design/observer_design.hpp"

namespace semiactive::observer_design {

// The design works on the online observer's model, gains and settings throughout.
using namespace observer;

namespace {

using OutputMatrix = Eigen::Matrix<double, kOutputs, kOutputs>;
constexpr int n = kAugmentedStates;
constexpr int p = kOutputs;

/// The decision variables: P (n(n+1)/2), Y_g (n p each, g < gains), R (p(p+1)/2).
constexpr int kPVars = n * (n + 1) / 2;
constexpr int kYVars = n * p;
constexpr int kRVars = p * (p + 1) / 2;

struct Variables {
  AugmentedMatrix P = AugmentedMatrix::Zero();
  std::vector<GainMatrix> Y;
  OutputMatrix R = OutputMatrix::Zero();
};

int gain_count(const ScaledModel& s) {
  return std::max(1, s.gains);
}

/// The model instances the disk LMIs are written at: the damping vertices, or the nominal model.
int vertex_count(const ScaledModel& s) {
  return s.A_vertices.empty() ? 1 : static_cast<int>(s.A_vertices.size());
}

/// The gain at vertex v (or at the nominal model, v = -1): sum_g w_g Y_g.
GainMatrix gain_at(const ScaledModel& s, const Variables& x, int v) {
  const std::vector<double>* w = nullptr;
  if (v >= 0 && !s.vertex_weights.empty()) w = &s.vertex_weights[static_cast<std::size_t>(v)];
  if (v < 0 && !s.nominal_weights.empty()) w = &s.nominal_weights;
  if (w == nullptr) return x.Y.front();
  GainMatrix Y = GainMatrix::Zero();
  for (std::size_t g = 0; g < x.Y.size(); ++g)
    if ((*w)[g] != 0.0) Y += (*w)[g] * x.Y[g];
  return Y;
}

/// What each LMI block is: 0 disk, 1 H2 (Gramian), 2 R >= L' P L.
struct Block {
  Eigen::MatrixXd matrix;
  int kind = 0;
};

void append_h2_blocks(std::vector<Block>& b, const AugmentedMatrix& A, const AugmentedOutputMatrix& C,
                      const Variables& x, const GainMatrix& Y, bool with_constant, bool with_r) {
  const AugmentedMatrix N = x.P * A - Y * C;
  Block h2{Eigen::MatrixXd(2 * n, 2 * n), 1};
  h2.matrix << x.P, N.transpose(), N, x.P;
  if (with_constant) h2.matrix.topLeftCorner<n, n>() -= AugmentedMatrix::Identity();
  b.push_back(std::move(h2));
  if (!with_r) return;
  Block r{Eigen::MatrixXd(p + n, p + n), 2};
  r.matrix << x.R, Y.transpose(), Y, x.P;
  b.push_back(std::move(r));
}

/// The LMI blocks at (P, Y_g, R): for each vertex the disk block, and the H2 blocks either at each
/// vertex (with its R block when the gain varies) or at the nominal model; `with_constant` false gives
/// the linear part only.
std::vector<Block> blocks(const ScaledModel& s, double mu, double radius, const Variables& x,
                          bool with_constant) {
  const int vertices = vertex_count(s);
  const bool vertex_h2 = s.A_vertices.empty() || s.h2_at_vertices;
  const bool one_gain = gain_count(s) == 1;
  std::vector<Block> b;
  for (int v = 0; v < vertices; ++v) {
    const AugmentedMatrix& A = s.A_vertices.empty() ? s.A : s.A_vertices[static_cast<std::size_t>(v)];
    const AugmentedOutputMatrix& C = s.C_vertices.empty() ? s.C : s.C_vertices[static_cast<std::size_t>(v)];
    const GainMatrix Y = gain_at(s, x, s.A_vertices.empty() ? -1 : v);
    const AugmentedMatrix Nd = (x.P * A - Y * C - mu * x.P) / radius;
    Block disk{Eigen::MatrixXd(2 * n, 2 * n), 0};
    disk.matrix << x.P, Nd.transpose(), Nd, x.P;
    b.push_back(std::move(disk));
    if (vertex_h2) append_h2_blocks(b, A, C, x, Y, with_constant, !one_gain);
  }
  if (!vertex_h2) {
    append_h2_blocks(b, s.A, s.C, x, gain_at(s, x, -1), with_constant, true);
  } else if (one_gain) {
    Block r{Eigen::MatrixXd(p + n, p + n), 2};
    r.matrix << x.R, x.Y.front().transpose(), x.Y.front(), x.P;
    b.push_back(std::move(r));
  }
  return b;
}

#if SEMIACTIVE_WITH_CSDP
// The packing of the variables into CSDP's vector: only the CSDP solve needs it.
int variable_count(int gains) {
  return kPVars + gains * kYVars + kRVars;
}

Variables zero_variables(const ScaledModel& s) {
  Variables x;
  x.Y.assign(static_cast<std::size_t>(gain_count(s)), GainMatrix::Zero());
  return x;
}

/// Sets variable k (0-based) of x to `value` (x otherwise untouched).
void set_variable(Variables& x, int k, double value) {
  if (k < kPVars) {
    int j = 0;
    while ((j + 1) * (j + 2) / 2 <= k) ++j;
    const int i = k - j * (j + 1) / 2;
    x.P(i, j) = x.P(j, i) = value;
    return;
  }
  k -= kPVars;
  const int gains = static_cast<int>(x.Y.size());
  if (k < gains * kYVars) {
    const int g = k / kYVars, r = k % kYVars;
    x.Y[static_cast<std::size_t>(g)](r % n, r / n) = value;
    return;
  }
  k -= gains * kYVars;
  int j = 0;
  while ((j + 1) * (j + 2) / 2 <= k) ++j;
  const int i = k - j * (j + 1) / 2;
  x.R(i, j) = x.R(j, i) = value;
}

Variables unpack(const ScaledModel& s, const Eigen::VectorXd& v) {
  Variables x = zero_variables(s);
  for (int k = 0; k < v.size(); ++k) set_variable(x, k, v(k));
  return x;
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

#endif  // SEMIACTIVE_WITH_CSDP

}  // namespace

Eigen::Vector3d lmi_min_eigenvalues(const ScaledModel& scaled, double mu, double radius,
                                    const AugmentedMatrix& P, const std::vector<GainMatrix>& Y,
                                    const OutputMatrix& R) {
  Variables x{P, Y, R};
  if (static_cast<int>(x.Y.size()) != gain_count(scaled))
    throw std::invalid_argument("lmi_min_eigenvalues: wrong number of gains");
  Eigen::Vector3d m = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  for (const Block& b : blocks(scaled, mu, radius, x, true)) {
    m(b.kind) = std::min(m(b.kind),
                         Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(b.matrix).eigenvalues().minCoeff());
  }
  return m;
}

Eigen::Vector3d lmi_min_eigenvalues(const ScaledModel& scaled, double mu, double radius,
                                    const AugmentedMatrix& P, const GainMatrix& Y, const OutputMatrix& R) {
  return lmi_min_eigenvalues(scaled, mu, radius, P, std::vector<GainMatrix>{Y}, R);
}

bool lmi_design_available() noexcept {
  return SEMIACTIVE_WITH_CSDP != 0;
}

#if SEMIACTIVE_WITH_CSDP
namespace {

/// CSDP's C = margin I - F_0, block by block (1-based, each dense in Fortran order).
blockmatrix csdp_constant(const std::vector<Block>& F0, double margin) {
  const int nblocks = static_cast<int>(F0.size());
  blockmatrix C{};
  C.nblocks = nblocks;
  C.blocks = c_alloc<blockrec>(static_cast<std::size_t>(nblocks) + 1);
  for (int b = 1; b <= nblocks; ++b) {
    const Eigen::MatrixXd& f0 = F0[static_cast<std::size_t>(b - 1)].matrix;
    const int size = static_cast<int>(f0.rows());
    C.blocks[b].blockcategory = MATRIX;
    C.blocks[b].blocksize = size;
    C.blocks[b].data.mat = c_alloc<double>(static_cast<std::size_t>(size) * size);
    for (int j = 0; j < size; ++j)
      for (int i = 0; i < size; ++i)
        C.blocks[b].data.mat[j * size + i] = (i == j ? margin : 0.0) - f0(i, j);  // Fortran order
  }
  return C;
}

/// The upper triangle's nonzeros of block `b` of constraint `k` as CSDP's sparse block (1-based);
/// null when the block has none.
sparseblock* csdp_sparse_block(const Eigen::MatrixXd& f, int b, int k) {
  const int size = static_cast<int>(f.rows());
  int count = 0;
  for (int j = 0; j < size; ++j)
    for (int i = 0; i <= j; ++i)
      if (f(i, j) != 0.0) ++count;
  if (count == 0) return nullptr;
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
  block->nextbyblock = nullptr;
  return block;
}

/// The solution's matrices from the SDP's variables v: P, the gain variables, R, gamma, the gains
/// L_s = P^-1 Y (NaN when P or Y is not finite) and the LMIs' smallest eigenvalues there.
void unpack_solution(const ScaledModel& scaled, const Eigen::VectorXd& v, double mu, double radius,
                     LmiSolution& solution) {
  const Variables x = unpack(scaled, v);
  solution.P = x.P;
  solution.Y = gain_at(scaled, x, -1);
  solution.Y_gains = x.Y;
  solution.R = x.R;
  solution.gamma = std::sqrt(std::max(0.0, x.R.trace()));
  const bool finite = x.P.allFinite() &&
                      std::all_of(x.Y.begin(), x.Y.end(), [](const GainMatrix& Y) { return Y.allFinite(); });
  const Eigen::LDLT<AugmentedMatrix> P_factor(x.P);
  for (const GainMatrix& Y : x.Y) {
    GainMatrix L = GainMatrix::Constant(std::nan(""));
    if (finite) L = P_factor.solve(Y);
    solution.L_gains_scaled.push_back(L);
  }
  solution.L_scaled = finite ? P_factor.solve(solution.Y).eval() : GainMatrix::Constant(std::nan(""));
  solution.min_eigenvalues = lmi_min_eigenvalues(scaled, mu, radius, x.P, x.Y, x.R);
}

}  // namespace

LmiSolution solve_h2_lmi(const ScaledModel& scaled, const DesignSettings& settings) {
  const double mu = settings.mu, radius = settings.radius;
  // F_0 (the constant part) and F_i = F(e_i) - F_0 for each variable.
  const int kVars = variable_count(gain_count(scaled));
  const std::vector<Block> F0 = blocks(scaled, mu, radius, zero_variables(scaled), true);
  const int nblocks = static_cast<int>(F0.size());
  int total = 0;
  for (const Block& b : F0) total += static_cast<int>(b.matrix.rows());
  blockmatrix C = csdp_constant(F0, settings.lmi_margin);

  double* a = c_alloc<double>(kVars + 1);
  constraintmatrix* constraints = c_alloc<constraintmatrix>(kVars + 1);
  Variables unit = zero_variables(scaled);
  for (int k = 1; k <= kVars; ++k) {
    set_variable(unit, k - 1, 1.0);
    a[k] = unit.R.trace();  // the objective: trace(R)
    const std::vector<Block> Fk = blocks(scaled, mu, radius, unit, false);
    set_variable(unit, k - 1, 0.0);
    constraints[k].blocks = nullptr;
    for (int b = nblocks; b >= 1; --b) {  // prepend: the list ends in increasing block order
      sparseblock* block = csdp_sparse_block(Fk[static_cast<std::size_t>(b - 1)].matrix, b, k);
      if (block == nullptr) continue;
      block->next = constraints[k].blocks;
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
  unpack_solution(scaled, v, mu, radius, solution);
  solution.variables = kVars;
  solution.blocks = nblocks;
  return solution;
}

#else

LmiSolution solve_h2_lmi(const ScaledModel&, const DesignSettings&) {
  throw std::runtime_error(
      "the observer's LMI design needs CSDP: semiactive was configured without it (SEMIACTIVE_WITH_CSDP=OFF "
      "or CSDP not found; Debian libsdp-dev); method = \"riccati\" designs without it");
}

#endif  // SEMIACTIVE_WITH_CSDP

}  // namespace semiactive::observer_design
