#pragma once
/// Test problems for the solver tests: random well-posed OCP QPs and a badly scaled suspension-like one.
#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/Dense>

#include "semiactive/solver/ocp_qp.hpp"

namespace semiactive::solver::testing {

struct RandomQpOptions {
  bool input_bounds = true;
  bool state_bounds = true;
  double infinite_fraction = 0.3;  ///< fraction of bound entries left infinite
  double tightness = 0.5;          ///< bounds at about this times the unconstrained magnitude
};

inline Eigen::MatrixXd random_matrix(std::mt19937& g, Eigen::Index r, Eigen::Index c) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::MatrixXd m(r, c);
  for (Eigen::Index j = 0; j < c; ++j)
    for (Eigen::Index i = 0; i < r; ++i) m(i, j) = n(g);
  return m;
}

/// Random convex problem: A with spectral radius about 1, PSD stage Hessians with R > 0, cross terms S,
/// linear terms, and bounds of which many are active at the optimum and some infinite.
inline OcpQp random_ocp_qp(const QpDimensions& d, unsigned seed, const RandomQpOptions& o = {}) {
  std::mt19937 g(seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  OcpQp qp(d);
  Eigen::MatrixXd A = random_matrix(g, d.nx, d.nx);
  const double rho = A.eigenvalues().cwiseAbs().maxCoeff();
  A *= (0.8 + 0.4 * uni(g)) / rho;
  const Eigen::MatrixXd B = random_matrix(g, d.nx, d.nu);
  qp.x0 = 2.0 * random_matrix(g, d.nx, 1);
  for (Eigen::Index k = 0; k <= d.N; ++k) {
    const Eigen::MatrixXd L = random_matrix(g, d.nx + d.nu, d.nx + d.nu);
    Eigen::MatrixXd H = L * L.transpose() / static_cast<double>(d.nx + d.nu);
    H.diagonal().head(d.nu).array() += 0.1;  // R > 0
    if (uni(g) < 0.5) H.bottomRightCorner(d.nx, d.nx).diagonal().array() += 0.5;
    if (k < d.N) {
      qp.A[k] = A;
      qp.B[k] = B;
      qp.b[k] = 0.1 * random_matrix(g, d.nx, 1);
      qp.R[k] = H.topLeftCorner(d.nu, d.nu);
      qp.S[k] = H.topRightCorner(d.nu, d.nx);
      qp.r[k] = 0.1 * random_matrix(g, d.nu, 1);
    }
    qp.Q[k] = H.bottomRightCorner(d.nx, d.nx);
    qp.q[k] = 0.1 * random_matrix(g, d.nx, 1);
  }
  // Bounds around a feasible trajectory (random inputs, simulated states), so the problem is feasible;
  // the optimum (near zero, pulled by the cost) then has many of them active.
  auto bounds = [&](Eigen::VectorXd& lb, Eigen::VectorXd& ub, const Eigen::VectorXd& centre, double mag) {
    for (Eigen::Index i = 0; i < lb.size(); ++i) {
      if (uni(g) >= o.infinite_fraction) lb[i] = centre[i] - mag * (0.2 + uni(g));
      if (uni(g) >= o.infinite_fraction) ub[i] = centre[i] + mag * (0.2 + uni(g));
    }
  };
  Eigen::VectorXd x = qp.x0;
  for (Eigen::Index k = 0; k < d.N; ++k) {
    const Eigen::VectorXd u = o.tightness * random_matrix(g, d.nu, 1);
    if (o.input_bounds) bounds(qp.lbu[k], qp.ubu[k], u, o.tightness);
    x = A * x + B * u + qp.b[k];
    if (o.state_bounds) bounds(qp.lbx[k + 1], qp.ubx[k + 1], x, 0.5 + x.lpNorm<Eigen::Infinity>() * 0.2);
  }
  return qp;
}

/// Badly scaled problem as in the suspension: inputs of order 1e3 (forces, N), states of order 1e-2 (m),
/// box bounds on u only, a lightly damped oscillating A, output-type weights.
inline OcpQp suspension_like_qp(const QpDimensions& d, unsigned seed) {
  std::mt19937 g(seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  OcpQp qp(d);
  // Continuous-time: chain of damped oscillators, discretised by a few Euler substeps (Ts = 5 ms).
  const double ts = 0.005;
  Eigen::MatrixXd Ac = Eigen::MatrixXd::Zero(d.nx, d.nx);
  for (Eigen::Index i = 0; i + 1 < d.nx; i += 2) {
    const double w = 2 * M_PI * (1.0 + 12.0 * uni(g)), zeta = 0.05 + 0.3 * uni(g);
    Ac(i, i + 1) = 1.0;
    Ac(i + 1, i) = -w * w;
    Ac(i + 1, i + 1) = -2 * zeta * w;
    if (i + 2 < d.nx) Ac(i + 1, i + 2) = 0.3 * w * w * uni(g);
  }
  if (d.nx % 2 == 1) Ac(d.nx - 1, d.nx - 1) = -5.0;
  Eigen::MatrixXd Bc = 1e-3 * random_matrix(g, d.nx, d.nu);  // accelerations per newton, order 1e-3 m/s^2 / N
  Eigen::MatrixXd A = Eigen::MatrixXd::Identity(d.nx, d.nx);
  Eigen::MatrixXd Bd = Eigen::MatrixXd::Zero(d.nx, d.nu);
  const int sub = 20;
  const Eigen::MatrixXd step = Eigen::MatrixXd::Identity(d.nx, d.nx) + ts / sub * Ac;
  for (int s = 0; s < sub; ++s) {
    Bd = step * Bd + ts / sub * Bc;
    A = step * A;
  }
  const Eigen::MatrixXd C = random_matrix(g, d.nx, d.nx);
  Eigen::MatrixXd Q = 1e4 * (C.transpose() * C) / static_cast<double>(d.nx);  // states 1e-2 -> cost order 1
  const Eigen::MatrixXd R = 1e-6 * Eigen::MatrixXd::Identity(d.nu, d.nu);     // forces 1e3 -> cost order 1
  for (Eigen::Index k = 0; k < d.N; ++k) {
    qp.A[k] = A;
    qp.B[k] = Bd;
    qp.Q[k] = Q;
    qp.R[k] = R;
    qp.lbu[k].setConstant(-1500.0);
    qp.ubu[k].setConstant(1500.0);
    for (Eigen::Index j = 0; j < d.nu; j += 2)
      qp.lbu[k][j] = 200.0;  // some semi-active-like one-sided ranges
  }
  qp.Q[d.N] = 10.0 * Q;
  qp.x0 = 0.02 * random_matrix(g, d.nx, 1);
  return qp;
}

/// The same problem with the inputs in other units: u_new_j = u_j / unit_j (unit_j: size of one new unit in
/// the old ones), so B, S, R, r and the input bounds change and the optimum (in old units) does not.
inline OcpQp in_input_units(const OcpQp& p, const Eigen::VectorXd& unit) {
  OcpQp qp = p;
  const auto D = unit.asDiagonal();
  for (Eigen::Index k = 0; k < p.dims.N; ++k) {
    qp.B[k] = p.B[k] * D;
    qp.S[k] = D * p.S[k];
    qp.R[k] = D * p.R[k] * D;
    qp.r[k] = D * p.r[k];
    qp.lbu[k] = p.lbu[k].cwiseQuotient(unit);
    qp.ubu[k] = p.ubu[k].cwiseQuotient(unit);
    qp.D[k] = p.D[k] * D;
  }
  return qp;
}

/// The same problem with the states in other units: x_new_i = x_i / unit_i.
inline OcpQp in_state_units(const OcpQp& p, const Eigen::VectorXd& unit) {
  OcpQp qp = p;
  const auto D = unit.asDiagonal();
  const auto Dinv = unit.cwiseInverse().asDiagonal();
  qp.x0 = p.x0.cwiseQuotient(unit);
  for (Eigen::Index k = 0; k <= p.dims.N; ++k) {
    qp.Q[k] = D * p.Q[k] * D;
    qp.q[k] = D * p.q[k];
    qp.lbx[k] = p.lbx[k].cwiseQuotient(unit);
    qp.ubx[k] = p.ubx[k].cwiseQuotient(unit);
    qp.C[k] = p.C[k] * D;
    if (k == p.dims.N) break;
    qp.A[k] = Dinv * p.A[k] * D;
    qp.B[k] = Dinv * p.B[k];
    qp.b[k] = p.b[k].cwiseQuotient(unit);
    qp.S[k] = p.S[k] * D;
  }
  return qp;
}

/// The same problem with ng general rows per stage and ng_terminal terminal ones, all zero and unbounded.
inline OcpQp with_rows(const OcpQp& p, Eigen::Index ng, Eigen::Index ng_terminal) {
  QpDimensions d = p.dims;
  d.ng = ng;
  d.ng_terminal = ng_terminal;
  OcpQp qp(d);
  qp.x0 = p.x0;
  qp.A = p.A;
  qp.B = p.B;
  qp.b = p.b;
  qp.Q = p.Q;
  qp.S = p.S;
  qp.R = p.R;
  qp.q = p.q;
  qp.r = p.r;
  qp.lbu = p.lbu;
  qp.ubu = p.ubu;
  qp.lbx = p.lbx;
  qp.ubx = p.ubx;
  return qp;
}

/// The largest value of c'x_1 that an admissible u_0 reaches, after boxing u_0 (an infinite side made
/// finite): what the infeasible problems are built from (a bound above it admits no trajectory).
inline double reach_of_first_state(OcpQp& qp, const Eigen::RowVectorXd& c) {
  const Eigen::Index nu = qp.dims.nu;
  Eigen::VectorXd mid(nu), half(nu);
  for (Eigen::Index j = 0; j < nu; ++j) {
    if (!std::isfinite(qp.lbu[0][j])) qp.lbu[0][j] = -1.0;
    if (!std::isfinite(qp.ubu[0][j])) qp.ubu[0][j] = qp.lbu[0][j] + 2.0;
    mid[j] = 0.5 * (qp.lbu[0][j] + qp.ubu[0][j]);
    half[j] = 0.5 * (qp.ubu[0][j] - qp.lbu[0][j]);
  }
  const Eigen::RowVectorXd cB = c * qp.B[0];
  return c.dot(qp.A[0] * qp.x0 + qp.b[0] + qp.B[0] * mid) + cB.cwiseAbs().dot(half);
}

/// Rounding-level entries where a matrix product leaves them instead of zeros: every exact zero of
/// A, B, Q, S, R becomes +-1e-34 .. 1e-30 times its matrix's largest entry (Q, R kept symmetric).
inline void add_rounding_level_entries(OcpQp& qp, std::mt19937& g) {
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  auto fill = [&](Eigen::MatrixXd& m, bool symmetric) {
    if (m.size() == 0) return;
    const double big = std::max(m.cwiseAbs().maxCoeff(), 1.0);
    for (Eigen::Index j = 0; j < m.cols(); ++j)
      for (Eigen::Index i = symmetric ? j : 0; i < m.rows(); ++i)
        if (m(i, j) == 0.0) {
          m(i, j) = big * std::pow(10.0, -34.0 + 4.0 * std::abs(uni(g))) * (uni(g) < 0 ? -1.0 : 1.0);
          if (symmetric) m(j, i) = m(i, j);
        }
  };
  for (auto& m : qp.A) fill(m, false);
  for (auto& m : qp.B) fill(m, false);
  for (auto& m : qp.S) fill(m, false);
  for (auto& m : qp.Q) fill(m, true);
  for (auto& m : qp.R) fill(m, true);
  for (auto& m : qp.C) fill(m, false);
  for (auto& m : qp.D) fill(m, false);
}

/// A suspension-like problem as another tool writes it: output weights (Q of rank 2 with exact zero rows
/// for the states no output sees, then rounding-level entries in place of the zeros), input bounds only.
inline OcpQp output_weighted_qp(const QpDimensions& d, unsigned seed) {
  OcpQp qp = suspension_like_qp(d, seed);
  std::mt19937 g(seed + 1000);
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(2, d.nx);
  C.leftCols(std::min<Eigen::Index>(4, d.nx)) = random_matrix(g, 2, std::min<Eigen::Index>(4, d.nx));
  const Eigen::MatrixXd Q = 1e4 * C.transpose() * C;
  for (Eigen::Index k = 0; k <= d.N; ++k) qp.Q[k] = k == d.N ? Eigen::MatrixXd(10.0 * Q) : Q;
  add_rounding_level_entries(qp, g);
  return qp;
}

}  // namespace semiactive::solver::testing
