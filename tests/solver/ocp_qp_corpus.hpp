#pragma once
/// A corpus of OCP QPs with the traits of real data, generated from an index (problem i is always the same):
/// horizons 1..100; rounding-level entries where a product leaves zeros; inputs and states in bad units
/// (1e-4 .. 1e3 of the natural ones); one-sided, infinite, state and terminal bounds; rank-deficient PSD
/// stage Hessians with cross terms; time-varying models; and about one problem in twelve infeasible by
/// construction (a state bound at stage 1 beyond what any admissible u_0 reaches).
#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include <Eigen/Dense>

#include "random_ocp_qp.hpp"
#include "semiactive/solver/ocp_qp.hpp"

namespace semiactive::solver::testing {

struct CorpusProblem {
  OcpQp qp;
  bool infeasible = false;  ///< infeasible by construction
  std::string traits;       ///< what the generator chose, for messages
  explicit CorpusProblem(const QpDimensions& d) : qp(d) {}
};

/// Problem `index` of the corpus.
inline CorpusProblem corpus_problem(unsigned index) {
  std::mt19937 g(0x9e3779b9u ^ (index * 2654435761u));
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  auto chance = [&](double p) { return uni(g) < p; };
  auto pick = [&](int lo, int hi) { return lo + static_cast<int>(uni(g) * (hi - lo + 1) * 0.999999); };
  // Horizons: mostly short (as MPC), some long.
  const double h = uni(g);
  const Eigen::Index N = h < 0.6 ? pick(1, 20) : (h < 0.9 ? pick(21, 50) : pick(51, 100));
  const Eigen::Index nx = pick(1, 20), nu = pick(1, 6);
  const QpDimensions d{N, nx, nu};
  CorpusProblem c(d);
  OcpQp& qp = c.qp;
  std::string& t = c.traits;
  t = "N=" + std::to_string(N) + " nx=" + std::to_string(nx) + " nu=" + std::to_string(nu);

  // Dynamics: spectral radius 0.5 .. 1.2 (some unstable), time-varying with some probability.
  const bool time_varying = chance(0.25);
  Eigen::MatrixXd A0 = random_matrix(g, nx, nx);
  A0 *= (0.5 + 0.7 * uni(g)) / std::max(A0.eigenvalues().cwiseAbs().maxCoeff(), 1e-12);
  const Eigen::MatrixXd B0 = random_matrix(g, nx, nu);
  if (time_varying) t += " time-varying";
  // Stage Hessians [Q S'; S R] = L L' + R-regularisation: rank-deficient PSD, with cross terms (or none).
  const bool cross = chance(0.5);
  const Eigen::Index rank = pick(1, static_cast<int>(nx + nu));
  t += " rank=" + std::to_string(rank) + (cross ? " cross" : "");
  auto hessian = [&]() {
    const Eigen::MatrixXd L = random_matrix(g, nx + nu, rank);
    Eigen::MatrixXd H = L * L.transpose() / static_cast<double>(rank);
    if (!cross) {
      H.topRightCorner(nx, nu).setZero();
      H.bottomLeftCorner(nu, nx).setZero();
    }
    // R > 0 whatever L's rank, without touching the (rank-deficient) state block.
    H.bottomRightCorner(nu, nu).diagonal().array() += 0.01 + 0.5 * uni(g);
    return H;
  };
  const Eigen::MatrixXd H0 = hessian();
  for (Eigen::Index k = 0; k <= N; ++k) {
    const Eigen::MatrixXd H = time_varying ? hessian() : H0;
    qp.Q[k] = H.topLeftCorner(nx, nx);
    qp.q[k] = 0.3 * random_matrix(g, nx, 1);
    if (k == N) break;
    qp.A[k] = time_varying ? Eigen::MatrixXd(A0 + 0.05 * random_matrix(g, nx, nx)) : A0;
    qp.B[k] = time_varying ? Eigen::MatrixXd(B0 * (1.0 + 0.2 * uni(g))) : B0;
    qp.b[k] = chance(0.5) ? Eigen::VectorXd(0.1 * random_matrix(g, nx, 1)) : Eigen::VectorXd::Zero(nx);
    qp.S[k] = H.bottomLeftCorner(nu, nx);
    qp.R[k] = H.bottomRightCorner(nu, nu);
    qp.r[k] = 0.3 * random_matrix(g, nu, 1);
  }
  qp.x0 = 2.0 * random_matrix(g, nx, 1);

  // Bounds around a feasible trajectory (random admissible inputs, simulated states): each entry two-sided,
  // one-sided or infinite; state bounds on some stages and the terminal one.
  const double p_ubound = 0.8, p_xbound = chance(0.5) ? 0.3 : 0.0, p_terminal = chance(0.3) ? 0.5 : 0.0;
  auto bounds = [&](Eigen::VectorXd& lb, Eigen::VectorXd& ub, const Eigen::VectorXd& centre, double mag,
                    double p) {
    for (Eigen::Index i = 0; i < lb.size(); ++i) {
      if (!chance(p)) continue;
      const double kind = uni(g);
      if (kind < 0.6 || kind >= 0.8) lb[i] = centre[i] - mag * (0.05 + uni(g));
      if (kind >= 0.6) ub[i] = centre[i] + mag * (0.05 + uni(g));
    }
  };
  Eigen::VectorXd x = qp.x0;
  for (Eigen::Index k = 0; k < N; ++k) {
    const Eigen::VectorXd u = 0.5 * random_matrix(g, nu, 1);
    bounds(qp.lbu[k], qp.ubu[k], u, 0.5, p_ubound);
    x = qp.A[k] * x + qp.B[k] * u + qp.b[k];
    const double mag = 0.3 + 0.2 * x.lpNorm<Eigen::Infinity>();
    bounds(qp.lbx[k + 1], qp.ubx[k + 1], x, mag, k + 1 == N ? std::max(p_xbound, p_terminal) : p_xbound);
  }
  if (p_xbound > 0) t += " state-bounds";
  if (p_terminal > 0) t += " terminal-bounds";

  // Infeasible by construction: u_0 boxed, and x_1[i] bounded below beyond the largest value it can reach.
  if (chance(1.0 / 12.0)) {
    c.infeasible = true;
    t += " INFEASIBLE";
    Eigen::VectorXd mid(nu), half(nu);
    for (Eigen::Index j = 0; j < nu; ++j) {
      if (!std::isfinite(qp.lbu[0][j])) qp.lbu[0][j] = -1.0;
      if (!std::isfinite(qp.ubu[0][j])) qp.ubu[0][j] = qp.lbu[0][j] + 2.0;
      mid[j] = 0.5 * (qp.lbu[0][j] + qp.ubu[0][j]);
      half[j] = 0.5 * (qp.ubu[0][j] - qp.lbu[0][j]);
    }
    const Eigen::Index i = pick(0, static_cast<int>(nx - 1));
    const double reach_max =
        (qp.A[0] * qp.x0 + qp.b[0] + qp.B[0] * mid)[i] + qp.B[0].row(i).cwiseAbs() * half;
    qp.lbx[1][i] = reach_max + 0.5 + 0.5 * std::abs(reach_max);
    qp.ubx[1][i] = std::max(qp.ubx[1][i], qp.lbx[1][i] + 1.0);
  }

  // Rounding-level entries where the products left zeros (the zero rows of a rank-deficient Q stay PSD to
  // rounding), then bad units of inputs and states.
  if (chance(0.5)) {
    add_rounding_level_entries(qp, g);
    t += " rounding-level";
  }
  const double units[] = {1e-4, 1e-2, 1.0, 1.0, 1e3};
  if (chance(0.6)) {
    Eigen::VectorXd unit(nu);
    for (Eigen::Index j = 0; j < nu; ++j) unit[j] = units[pick(0, 4)];
    qp = in_input_units(qp, unit);
    t += " input-units";
  }
  if (chance(0.4)) {
    Eigen::VectorXd unit(nx);
    for (Eigen::Index j = 0; j < nx; ++j) unit[j] = units[pick(0, 4)];
    qp = in_state_units(qp, unit);
    t += " state-units";
  }
  return c;
}

}  // namespace semiactive::solver::testing
