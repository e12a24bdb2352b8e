#include "semiactive/limit/clairvoyant_limit.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "semiactive/solver/fmpc_solver.hpp"

namespace semiactive::limit {

namespace {

void require(bool ok, const char* key, const char* reason) {
  if (!ok) throw std::invalid_argument(std::string("limit: ") + key + ": " + reason);
}

/// Fills the Gauss-Newton LQ problem about `trajectory` (stage costs, dynamics on [X; z]) and the box of
/// the step. Returns false if a derivative is not finite.
bool linearise(const LimitPlant& plant, const LimitObjective& objective,
               const std::vector<model::CornerVector>& u, const Trajectory& trajectory, double radius,
               solver::OcpQp& qp) {
  const long N = static_cast<long>(u.size());
  const int nz = objective.states(), rc = objective.comfort_rows(), rt = objective.tyre_rows();
  const Eigen::Index values = static_cast<Eigen::Index>(kSampleValues) * plant.steps_per_period();
  const Eigen::Index nx = kPeriodStates + nz, nv = nx + kCommands;
  Eigen::VectorXd weight = Eigen::VectorXd::Ones(rc + rt);
  weight.tail(rt).setConstant(std::sqrt(objective.tyre_load_weight()));
  PeriodJacobian jac;
  PeriodSamples samples;
  PeriodState next;
  // d[samples; z] / d[X; z; u] of a period.
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(values + nz, nv);
  D.block(values, kPeriodStates, nz, nz).setIdentity();
  Eigen::VectorXd v(values + nz), r(rc + rt);
  Eigen::MatrixXd Jr(rc + rt, nv), Jz(nz, nv), H(nv, nv);
  Eigen::VectorXd g(nv);
  std::vector<Eigen::Matrix<double, kCommands, kCommands>> Huu(u.size());
  double scale = 0.0;
  const model::DampingBounds& b = plant.bounds();
  for (long k = 0; k < N; ++k) {
    const auto i = static_cast<std::size_t>(k);
    double t = trajectory.times[i];
    plant.period(t, trajectory.states[i], u[i], next, samples, &jac);
    D.topLeftCorner(values, kPeriodStates) = jac.samples.leftCols<kPeriodStates>();
    D.topRightCorner(values, kCommands) = jac.samples.rightCols<kCommands>();
    v.head(values) = Eigen::Map<const Eigen::VectorXd>(samples.data(), values);
    v.tail(nz) = trajectory.objective_states[i];
    const Eigen::MatrixXd& L = objective.residual_map(k);
    r.noalias() = L * v;
    r.array() *= weight.array();
    Jr.noalias() = L * D;
    Jr = weight.asDiagonal() * Jr;
    H.noalias() = 2.0 * Jr.transpose() * Jr;
    g.noalias() = 2.0 * Jr.transpose() * r;
    if (!H.allFinite() || !g.allFinite() || !jac.A.allFinite() || !jac.B.allFinite()) return false;
    Jz.noalias() = objective.state_map(k) * D;
    qp.A[i].topLeftCorner<kPeriodStates, kPeriodStates>() = jac.A;
    qp.A[i].bottomRows(nz) = Jz.leftCols(nx);
    qp.B[i].topRows<kPeriodStates>() = jac.B;
    qp.B[i].bottomRows(nz) = Jz.rightCols<kCommands>();
    qp.b[i].head<kPeriodStates>() = next - trajectory.states[i + 1];  // zero: the same simulation
    qp.b[i].tail(nz).setZero();
    qp.Q[i] = H.topLeftCorner(nx, nx);
    qp.S[i] = H.bottomLeftCorner(kCommands, nx);
    Huu[i] = H.bottomRightCorner<kCommands, kCommands>();
    qp.q[i] = g.head(nx);
    qp.r[i] = g.tail<kCommands>();
    scale = std::max(scale, Huu[i].diagonal().maxCoeff());
    for (int c = 0; c < kCommands; ++c) {
      qp.lbu[i](c) = std::max(b.c_min - u[i](c), -radius);
      qp.ubu[i](c) = std::min(b.c_max - u[i](c), radius);
    }
  }
  // R > 0 for the Riccati recursion: a Levenberg-Marquardt term far below the curvature of the objective.
  const double mu = scale > 0.0 ? 1e-6 * scale : 1e-12;
  for (std::size_t i = 0; i < u.size(); ++i)
    qp.R[i] = Huu[i] + mu * Eigen::Matrix<double, kCommands, kCommands>::Identity();
  // The run's last instant (W_k: the filter fed the last a_end alone).
  const Eigen::MatrixXd& T = objective.terminal_map();
  qp.Q[u.size()].setZero();
  qp.q[u.size()].setZero();
  qp.Q[u.size()].bottomRightCorner(nz, nz) = 2.0 * T.transpose() * T;
  qp.q[u.size()].tail(nz) = qp.Q[u.size()].bottomRightCorner(nz, nz) * trajectory.objective_states.back();
  return true;
}

}  // namespace

void check(const LimitSettings& s) {
  require(std::isfinite(s.tyre_load_weight) && s.tyre_load_weight >= 0.0, "tyre_load_weight",
          "must be finite and >= 0");
  require(s.max_iterations >= 1, "max_iterations", "must be >= 1");
  require(std::isfinite(s.initial_radius) && s.initial_radius >= 0.0, "initial_radius",
          "must be finite and >= 0 N s/m (0: a quarter of the damping range)");
  require(std::isfinite(s.min_radius) && s.min_radius > 0.0, "min_radius", "must be finite and > 0 N s/m");
  require(std::isfinite(s.tolerance) && s.tolerance > 0.0, "tolerance", "must be finite and > 0");
  require(std::isfinite(s.qp_tolerance) && s.qp_tolerance > 0.0, "qp_tolerance", "must be finite and > 0");
  require(
      std::isfinite(s.min_qp_tolerance) && s.min_qp_tolerance > 0.0 && s.min_qp_tolerance <= s.qp_tolerance,
      "min_qp_tolerance", "must be finite, > 0 and <= qp_tolerance");
}

LimitResult improve(const LimitPlant& plant, std::vector<model::CornerVector> start,
                    const LimitSettings& settings, const std::function<void(const LimitInfo&)>& progress) {
  check(settings);
  if (start.empty()) throw std::invalid_argument("limit: the run has no control period");
  const auto clock_start = std::chrono::steady_clock::now();
  const model::DampingBounds& b = plant.bounds();
  for (model::CornerVector& c : start) c = c.cwiseMax(b.c_min).cwiseMin(b.c_max);
  const double range = b.c_max - b.c_min;
  const LimitObjective objective(plant, static_cast<long>(start.size()), settings.comfort_weighting,
                                 settings.tyre_load_weight);
  LimitResult out;
  out.commands = std::move(start);
  out.trajectory = simulate(plant, objective, out.commands);
  LimitInfo& info = out.info;
  info.initial_cost = info.cost = out.trajectory.cost;
  double radius = settings.initial_radius > 0.0 ? settings.initial_radius : range / 4.0;
  const solver::QpDimensions dims{.N = static_cast<Eigen::Index>(out.commands.size()),
                                  .nx = kPeriodStates + objective.states(),
                                  .nu = kCommands};
  solver::OcpQp qp(dims);
  solver::FmpcSettings fmpc_settings = solver::FmpcSettings::accurate(settings.qp_tolerance);
  // The stage Hessians are Gauss-Newton ones, 2 J'J (+ mu I on R): PSD by construction, no eigenvalue check.
  fmpc_settings.check_convexity = false;
  solver::FmpcSolver fmpc(dims, fmpc_settings);
  double lq_tolerance = settings.qp_tolerance;
  bool same_lq_problem = false;  // solve the last LQ problem again (more tightly) without linearising
  std::vector<model::CornerVector> candidate(out.commands.size());
  info.stop = "iterations";
  while (info.iterations < settings.max_iterations) {
    auto tic = std::chrono::steady_clock::now();
    const auto lap = [&tic] {
      const auto now = std::chrono::steady_clock::now();
      const double s = std::chrono::duration<double>(now - tic).count();
      tic = now;
      return s;
    };
    if (!same_lq_problem) {
      const bool finite = linearise(plant, objective, out.commands, out.trajectory, radius, qp);
      info.seconds_linearise += lap();
      if (!finite) {
        info.stop = "lq problem: a derivative is not finite";
        break;
      }
    }
    same_lq_problem = false;
    const solver::FmpcInfo qp_info = fmpc.solve(qp);
    info.seconds_lq += lap();
    ++info.iterations;
    info.qp_iterations += qp_info.iterations;
    if (!solver::has_solution(qp_info.status)) {
      info.stop = "lq problem: " + std::string(solver::to_string(qp_info.status));
      break;
    }
    const solver::OcpQpSolution& step = fmpc.solution();
    const double predicted = -qp_info.objective;
    double largest = 0.0;
    for (std::size_t k = 0; k < candidate.size(); ++k) {
      candidate[k] = (out.commands[k] + step.u[k]).cwiseMax(b.c_min).cwiseMin(b.c_max);
      largest = std::max(largest, step.u[k].cwiseAbs().maxCoeff());
    }
    const bool solved = qp_info.status == solver::SolverStatus::solved;
    if (!solved) ++info.qp_failures;
    if (!(predicted > settings.tolerance * 1e-2 * info.cost)) {
      // Near the optimum the predicted decrease falls below what the LQ problem's tolerance resolves: solve
      // it again more tightly before calling the sequence converged.
      if (solved && lq_tolerance > settings.min_qp_tolerance) {
        lq_tolerance = std::max(settings.min_qp_tolerance, 1e-2 * lq_tolerance);
        fmpc_settings.tolerance = lq_tolerance;
        fmpc.set_settings(fmpc_settings);
        same_lq_problem = true;
        continue;
      }
      if (solved) {
        info.stop = "converged";
        break;
      }
      // An LQ problem FMPC could not solve to its tolerance predicts nothing: try a smaller region.
      radius *= 0.25;
      info.radius = radius;
      if (radius < settings.min_radius) {
        info.stop = "lq problem: " + std::string(solver::to_string(qp_info.status));
        break;
      }
      continue;
    }
    Trajectory trial = simulate(plant, objective, candidate);
    info.seconds_simulate += lap();
    const double decrease = out.trajectory.cost - trial.cost;
    const double ratio = decrease / predicted;
    if (decrease > 0.0) {
      out.commands.swap(candidate);
      out.trajectory = std::move(trial);
      info.cost = out.trajectory.cost;
      ++info.accepted;
      if (ratio > 0.75 && largest > 0.8 * radius) radius = std::min(2.0 * radius, range);
      if (ratio < 0.25) radius *= 0.5;
    } else {
      radius = std::min(0.25 * radius, 0.5 * largest);
    }
    info.radius = radius;
    if (progress) progress(info);
    if (decrease > 0.0 && decrease < settings.tolerance * info.cost) {
      info.stop = "converged";
      break;
    }
    if (radius < settings.min_radius) {
      info.stop = "radius";
      break;
    }
  }
  info.radius = radius;
  info.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
  return out;
}

}  // namespace semiactive::limit
