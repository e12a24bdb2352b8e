#pragma once
/// A corpus of OCP QPs with the traits of real data, generated from an index (problem i is always the same):
/// horizons 1..100; rounding-level entries where a product leaves zeros; inputs and states in bad units
/// (1e-4 .. 1e3 of the natural ones); one-sided, infinite, state and terminal bounds; rank-deficient PSD
/// stage Hessians with cross terms; time-varying models; general rows lg <= C x + D u <= ug on about a third
/// of the problems (a travel: a difference of two states; a force: a state times a rate plus an input; dense
/// rows; on the stages and the terminal stage); and about one problem in twelve infeasible by construction (a
/// state bound, or a general row, at stage 1 beyond what any admissible u_0 reaches).
#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "random_ocp_qp.hpp"
#include "semiactive/solver/ocp_qp.hpp"

namespace semiactive::solver::testing {

struct CorpusProblem {
  OcpQp qp;
  bool infeasible = false;  ///< infeasible by construction
  bool general = false;     ///< has general rows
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
  // General rows from a generator of their own, so that the problems without them stay what they were.
  std::mt19937 gr(0x85ebca6bu ^ (index * 2246822519u));
  auto general_chance = [&](double p) { return uni(gr) < p; };
  const bool general = general_chance(0.35);
  QpDimensions d{N, nx, nu};
  if (general) {
    d.ng = 1 + static_cast<Eigen::Index>(uni(gr) * 2.999);
    d.ng_terminal = general_chance(0.4) ? 1 + static_cast<Eigen::Index>(uni(gr) * 1.999) : 0;
  }
  CorpusProblem c(d);
  c.general = general;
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
  std::vector<Eigen::VectorXd> xs{x}, us;  // the feasible trajectory
  for (Eigen::Index k = 0; k < N; ++k) {
    const Eigen::VectorXd u = 0.5 * random_matrix(g, nu, 1);
    bounds(qp.lbu[k], qp.ubu[k], u, 0.5, p_ubound);
    x = qp.A[k] * x + qp.B[k] * u + qp.b[k];
    us.push_back(u);
    xs.push_back(x);
    const double mag = 0.3 + 0.2 * x.lpNorm<Eigen::Infinity>();
    bounds(qp.lbx[k + 1], qp.ubx[k + 1], x, mag, k + 1 == N ? std::max(p_xbound, p_terminal) : p_xbound);
  }
  if (p_xbound > 0) t += " state-bounds";
  if (p_terminal > 0) t += " terminal-bounds";

  // Infeasible by construction: u_0 boxed, and x_1[i] bounded below beyond the largest value it can reach.
  if (chance(1.0 / 12.0)) {
    c.infeasible = true;
    t += " INFEASIBLE";
    const Eigen::Index i = pick(0, static_cast<int>(nx - 1));
    const double reach_max = reach_of_first_state(qp, Eigen::RowVectorXd::Unit(nx, i));
    qp.lbx[1][i] = reach_max + 0.5 + 0.5 * std::abs(reach_max);
    qp.ubx[1][i] = std::max(qp.ubx[1][i], qp.lbx[1][i] + 1.0);
  }

  // General rows around the feasible trajectory: travels (x_a - x_b), forces (c x_a + u_j), dense rows.
  if (general) {
    auto pick_r = [&](Eigen::Index n) {
      return std::min<Eigen::Index>(n - 1, static_cast<Eigen::Index>(uni(gr) * n));
    };
    std::vector<int> kinds;
    std::string names;
    for (Eigen::Index k = 0; k <= N; ++k) {
      for (Eigen::Index i = 0; i < qp.C[k].rows(); ++i) {
        const double kind = uni(gr);
        const Eigen::Index a = pick_r(nx), bb = pick_r(nx);
        if (kind < 0.4) {  // travel: a row of x
          qp.C[k](i, a) = 1.0;
          if (bb != a) qp.C[k](i, bb) = -1.0;
        } else if (kind < 0.8 && k < N) {  // force: a row of [x; u]
          qp.C[k](i, a) = 0.5 + 2.0 * uni(gr);
          qp.D[k](i, pick_r(nu)) = 1.0;
        } else {  // dense
          qp.C[k].row(i) = random_matrix(gr, 1, nx);
          if (k < N) qp.D[k].row(i) = random_matrix(gr, 1, nu);
        }
        double v = qp.C[k].row(i).dot(xs[static_cast<std::size_t>(k)]);
        if (k < N) v += qp.D[k].row(i).dot(us[static_cast<std::size_t>(k)]);
        const double mag = 0.3 + 0.2 * std::abs(v), side = uni(gr);
        if (uni(gr) < 0.15) continue;  // infinite on both sides
        if (side < 0.6 || side >= 0.8) qp.lg[k][i] = v - mag * (0.05 + uni(gr));
        if (side >= 0.6) qp.ug[k][i] = v + mag * (0.05 + uni(gr));
      }
    }
    t += " general=" + std::to_string(d.ng) + "/" + std::to_string(d.ng_terminal);
    // Infeasible by a general row: a dense row of x_1 bounded below beyond what any admissible u_0 reaches.
    if (!c.infeasible && general_chance(1.0 / 8.0)) {
      const Eigen::Index row = 0;
      const std::size_t k = 1;  // the terminal stage when N = 1
      if (qp.C[k].rows() > 0) {
        qp.C[k].row(row) = random_matrix(gr, 1, nx);
        if (k < static_cast<std::size_t>(N)) qp.D[k].row(row).setZero();
        const double reach_max = reach_of_first_state(qp, qp.C[k].row(row));
        qp.lg[k][row] = reach_max + 0.5 + 0.5 * std::abs(reach_max);
        qp.ug[k][row] = kInfinity;
        c.infeasible = true;
        t += " INFEASIBLE-GENERAL";
      }
    }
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
