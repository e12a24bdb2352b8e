#include "semiactive/solver/ocp_qp.hpp"

#include <algorithm>
#include <cmath>

#include "semiactive/solver/ocp_qp_solution.hpp"

namespace semiactive::solver {
namespace {

template <class T>
bool all_sized(const std::vector<T>& v, std::size_t count, Eigen::Index rows, Eigen::Index cols) {
  if (v.size() != count) return false;
  return std::all_of(v.begin(), v.end(), [&](const T& m) { return m.rows() == rows && m.cols() == cols; });
}

/// Stage k's rows of a general-constraint member: ng, ng_terminal at k = N.
template <class T>
bool rows_sized(const std::vector<T>& v, std::size_t count, const QpDimensions& d, Eigen::Index cols) {
  if (v.size() != count) return false;
  for (std::size_t k = 0; k < v.size(); ++k)
    if (v[k].rows() != d.rows(static_cast<Eigen::Index>(k)) || v[k].cols() != cols) return false;
  return true;
}

std::vector<Eigen::MatrixXd> general_matrices(const QpDimensions& d, Eigen::Index count, Eigen::Index cols) {
  std::vector<Eigen::MatrixXd> m;
  m.reserve(static_cast<std::size_t>(count));
  for (Eigen::Index k = 0; k < count; ++k) m.push_back(Eigen::MatrixXd::Zero(d.rows(k), cols));
  return m;
}

std::vector<Eigen::VectorXd> general_vectors(const QpDimensions& d, double value) {
  std::vector<Eigen::VectorXd> v;
  v.reserve(static_cast<std::size_t>(d.N + 1));
  for (Eigen::Index k = 0; k <= d.N; ++k) v.push_back(Eigen::VectorXd::Constant(d.rows(k), value));
  return v;
}

/// a' M b without temporaries.
double bilinear(const Eigen::VectorXd& a, const Eigen::MatrixXd& M, const Eigen::VectorXd& b) {
  double s = 0.0;
  for (Eigen::Index j = 0; j < M.cols(); ++j) s += b[j] * M.col(j).dot(a);
  return s;
}

}  // namespace

OcpQp::OcpQp(const QpDimensions& d)
    : dims(d),
      x0(Eigen::VectorXd::Zero(d.nx)),
      A(d.N, Eigen::MatrixXd::Zero(d.nx, d.nx)),
      B(d.N, Eigen::MatrixXd::Zero(d.nx, d.nu)),
      b(d.N, Eigen::VectorXd::Zero(d.nx)),
      Q(d.N + 1, Eigen::MatrixXd::Zero(d.nx, d.nx)),
      S(d.N, Eigen::MatrixXd::Zero(d.nu, d.nx)),
      R(d.N, Eigen::MatrixXd::Zero(d.nu, d.nu)),
      q(d.N + 1, Eigen::VectorXd::Zero(d.nx)),
      r(d.N, Eigen::VectorXd::Zero(d.nu)),
      lbu(d.N, Eigen::VectorXd::Constant(d.nu, -kInfinity)),
      ubu(d.N, Eigen::VectorXd::Constant(d.nu, kInfinity)),
      lbx(d.N + 1, Eigen::VectorXd::Constant(d.nx, -kInfinity)),
      ubx(d.N + 1, Eigen::VectorXd::Constant(d.nx, kInfinity)),
      C(general_matrices(d, d.N + 1, d.nx)),
      D(general_matrices(d, d.N, d.nu)),
      lg(general_vectors(d, -kInfinity)),
      ug(general_vectors(d, kInfinity)) {}

bool OcpQp::has_consistent_sizes() const noexcept {
  if (!dims.valid()) return false;
  const auto n = static_cast<std::size_t>(dims.N);
  const auto nx = dims.nx, nu = dims.nu;
  return x0.size() == nx && all_sized(A, n, nx, nx) && all_sized(B, n, nx, nu) && all_sized(b, n, nx, 1) &&
         all_sized(Q, n + 1, nx, nx) && all_sized(S, n, nu, nx) && all_sized(R, n, nu, nu) &&
         all_sized(q, n + 1, nx, 1) && all_sized(r, n, nu, 1) && all_sized(lbu, n, nu, 1) &&
         all_sized(ubu, n, nu, 1) && all_sized(lbx, n + 1, nx, 1) && all_sized(ubx, n + 1, nx, 1) &&
         rows_sized(C, n + 1, dims, nx) && rows_sized(D, n, dims, nu) && rows_sized(lg, n + 1, dims, 1) &&
         rows_sized(ug, n + 1, dims, 1);
}

double objective(const OcpQp& p, const OcpQpSolution& s) noexcept {
  double f = 0.0;
  const auto N = static_cast<std::size_t>(p.dims.N);
  for (std::size_t k = 0; k < N; ++k) {
    const auto& x = s.x[k];
    const auto& u = s.u[k];
    f += 0.5 * bilinear(x, p.Q[k], x) + bilinear(u, p.S[k], x) + 0.5 * bilinear(u, p.R[k], u) +
         p.q[k].dot(x) + p.r[k].dot(u);
  }
  f += 0.5 * bilinear(s.x[N], p.Q[N], s.x[N]) + p.q[N].dot(s.x[N]);
  return f;
}

double max_bound_violation(const OcpQp& p, const OcpQpSolution& s) noexcept {
  double v = 0.0;
  auto check = [&v](const Eigen::VectorXd& z, const Eigen::VectorXd& lb, const Eigen::VectorXd& ub) {
    for (Eigen::Index i = 0; i < z.size(); ++i) {
      if (std::isfinite(lb[i])) v = std::max(v, lb[i] - z[i]);
      if (std::isfinite(ub[i])) v = std::max(v, z[i] - ub[i]);
    }
  };
  const auto N = static_cast<std::size_t>(p.dims.N);
  for (std::size_t k = 0; k < N; ++k) check(s.u[k], p.lbu[k], p.ubu[k]);
  for (std::size_t k = 1; k <= N; ++k) check(s.x[k], p.lbx[k], p.ubx[k]);
  for (std::size_t k = 0; k <= N; ++k) {
    for (Eigen::Index i = 0; i < p.C[k].rows(); ++i) {
      double g = p.C[k].row(i).dot(s.x[k]);
      if (k < N) g += p.D[k].row(i).dot(s.u[k]);
      if (std::isfinite(p.lg[k][i])) v = std::max(v, p.lg[k][i] - g);
      if (std::isfinite(p.ug[k][i])) v = std::max(v, g - p.ug[k][i]);
    }
  }
  return v;
}

double max_dynamics_residual(const OcpQp& p, const OcpQpSolution& s) noexcept {
  double v = (s.x[0] - p.x0).lpNorm<Eigen::Infinity>();
  const auto N = static_cast<std::size_t>(p.dims.N);
  for (std::size_t k = 0; k < N; ++k) {
    for (Eigen::Index i = 0; i < p.dims.nx; ++i) {
      const double e = p.A[k].row(i).dot(s.x[k]) + p.B[k].row(i).dot(s.u[k]) + p.b[k][i] - s.x[k + 1][i];
      v = std::max(v, std::abs(e));
    }
  }
  return v;
}

OcpQpSolution::OcpQpSolution(const QpDimensions& d)
    : x(d.N + 1, Eigen::VectorXd::Zero(d.nx)),
      u(d.N, Eigen::VectorXd::Zero(d.nu)),
      pi(d.N, Eigen::VectorXd::Zero(d.nx)),
      lam_lbu(d.N, Eigen::VectorXd::Zero(d.nu)),
      lam_ubu(d.N, Eigen::VectorXd::Zero(d.nu)),
      lam_lbx(d.N + 1, Eigen::VectorXd::Zero(d.nx)),
      lam_ubx(d.N + 1, Eigen::VectorXd::Zero(d.nx)),
      lam_lg(general_vectors(d, 0.0)),
      lam_ug(general_vectors(d, 0.0)) {}

void OcpQpSolution::shift() noexcept {
  auto shift_all = [](std::vector<Eigen::VectorXd>& v) {
    for (std::size_t k = 0; k + 1 < v.size(); ++k) v[k].swap(v[k + 1]);
    if (v.size() >= 2) v[v.size() - 1] = v[v.size() - 2];
  };
  shift_all(x);
  shift_all(u);
  shift_all(pi);
  shift_all(lam_lbu);
  shift_all(lam_ubu);
  shift_all(lam_lbx);
  shift_all(lam_ubx);
  // Stages 0..N-1 have ng rows, the terminal stage others: only the stage rows move.
  for (std::size_t k = 0; k + 2 < lam_lg.size(); ++k) {
    lam_lg[k].swap(lam_lg[k + 1]);
    lam_ug[k].swap(lam_ug[k + 1]);
  }
}

bool OcpQpSolution::has_sizes(const QpDimensions& d) const noexcept {
  const auto n = static_cast<std::size_t>(d.N);
  return all_sized(x, n + 1, d.nx, 1) && all_sized(u, n, d.nu, 1) && all_sized(pi, n, d.nx, 1) &&
         all_sized(lam_lbu, n, d.nu, 1) && all_sized(lam_ubu, n, d.nu, 1) &&
         all_sized(lam_lbx, n + 1, d.nx, 1) && all_sized(lam_ubx, n + 1, d.nx, 1) &&
         rows_sized(lam_lg, n + 1, d, 1) && rows_sized(lam_ug, n + 1, d, 1);
}

}  // namespace semiactive::solver
