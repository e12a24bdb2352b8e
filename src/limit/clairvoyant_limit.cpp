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

/// Fills the Gauss-Newton LQ problem about `trajectory` (stage costs, dynamics) and the box of the step.
/// Returns false if a derivative is not finite.
bool linearise(const LimitPlant& plant, const std::vector<model::CornerVector>& u,
               const Trajectory& trajectory, double lambda, double radius, solver::OcpQp& qp) {
  const long N = static_cast<long>(u.size());
  const Eigen::Matrix<double, 1, kSampleValues> weight = residual_weights(plant, N, lambda);
  const int n = plant.steps_per_period();
  PeriodJacobian jac;
  PeriodSamples samples;
  PeriodState next;
  Eigen::VectorXd r(static_cast<Eigen::Index>(kSampleValues) * n);
  SampleJacobian J;
  std::vector<Eigen::Matrix<double, kCommands, kCommands>> Huu(u.size());
  double scale = 0.0;
  const model::DampingBounds& b = plant.bounds();
  for (long k = 0; k < N; ++k) {
    const auto i = static_cast<std::size_t>(k);
    double t = trajectory.times[i];
    plant.period(t, trajectory.states[i], u[i], next, samples, &jac);
    for (int j = 0; j < n; ++j)
      for (int v = 0; v < kSampleValues; ++v) r(kSampleValues * j + v) = weight(v) * samples(j, v);
    J = jac.samples;
    for (Eigen::Index row = 0; row < J.rows(); ++row) J.row(row) *= weight(row % kSampleValues);
    const Eigen::Matrix<double, kPeriodVariables, kPeriodVariables> H = 2.0 * J.transpose() * J;
    const Eigen::Matrix<double, kPeriodVariables, 1> g = 2.0 * J.transpose() * r;
    if (!H.allFinite() || !g.allFinite() || !jac.A.allFinite() || !jac.B.allFinite()) return false;
    qp.A[i] = jac.A;
    qp.B[i] = jac.B;
    qp.b[i] = next - trajectory.states[i + 1];  // zero: the same simulation
    qp.Q[i] = H.topLeftCorner<kPeriodStates, kPeriodStates>();
    qp.S[i] = H.bottomLeftCorner<kCommands, kPeriodStates>();
    Huu[i] = H.bottomRightCorner<kCommands, kCommands>();
    qp.q[i] = g.head<kPeriodStates>();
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
  qp.Q[u.size()].setZero();
  qp.q[u.size()].setZero();
  return true;
}

/// The seconds since the last call (or since it was made).
class Lap {
 public:
  double operator()() {
    const auto now = std::chrono::steady_clock::now();
    const double s = std::chrono::duration<double>(now - tic_).count();
    tic_ = now;
    return s;
  }

 private:
  std::chrono::steady_clock::time_point tic_ = std::chrono::steady_clock::now();
};

/// The commands after the step, clipped to the bounds, into `candidate`; returns the step's largest move.
double clipped_step(const std::vector<model::CornerVector>& commands, const std::vector<Eigen::VectorXd>& u,
                    const model::DampingBounds& b, std::vector<model::CornerVector>& candidate) {
  double largest = 0.0;
  for (std::size_t k = 0; k < candidate.size(); ++k) {
    candidate[k] = (commands[k] + u[k]).cwiseMax(b.c_min).cwiseMin(b.c_max);
    largest = std::max(largest, u[k].cwiseAbs().maxCoeff());
  }
  return largest;
}

/// The trust region after a trial: grown when the model predicted well and the step reached the border,
/// shrunk when it predicted badly, cut below the step when the cost rose.
double next_radius(double radius, bool accepted, double ratio, double largest, double range) {
  if (!accepted) return std::min(0.25 * radius, 0.5 * largest);
  if (ratio > 0.75 && largest > 0.8 * radius) radius = std::min(2.0 * radius, range);
  if (ratio < 0.25) radius *= 0.5;
  return radius;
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
}

LimitResult improve(const LimitPlant& plant, std::vector<model::CornerVector> start,
                    const LimitSettings& settings, const std::function<void(const LimitInfo&)>& progress) {
  check(settings);
  if (start.empty()) throw std::invalid_argument("limit: the run has no control period");
  const auto clock_start = std::chrono::steady_clock::now();
  const model::DampingBounds& b = plant.bounds();
  for (model::CornerVector& c : start) c = c.cwiseMax(b.c_min).cwiseMin(b.c_max);
  const double lambda = settings.tyre_load_weight;
  const double range = b.c_max - b.c_min;
  LimitResult out;
  out.commands = std::move(start);
  out.trajectory = simulate(plant, out.commands, lambda);
  LimitInfo& info = out.info;
  info.initial_cost = info.cost = out.trajectory.cost;
  double radius = settings.initial_radius > 0.0 ? settings.initial_radius : range / 4.0;
  const solver::QpDimensions dims{
      .N = static_cast<Eigen::Index>(out.commands.size()), .nx = kPeriodStates, .nu = kCommands};
  solver::OcpQp qp(dims);
  solver::FmpcSettings fmpc_settings = solver::FmpcSettings::accurate(settings.qp_tolerance);
  // The stage Hessians are Gauss-Newton ones, 2 J'J (+ mu I on R): PSD by construction, no eigenvalue check.
  fmpc_settings.check_convexity = false;
  solver::FmpcSolver fmpc(dims, fmpc_settings);
  std::vector<model::CornerVector> candidate(out.commands.size());
  info.stop = "iterations";
  while (info.iterations < settings.max_iterations) {
    Lap lap;
    const bool finite = linearise(plant, out.commands, out.trajectory, lambda, radius, qp);
    info.seconds_linearise += lap();
    if (!finite) {
      info.stop = "lq problem: a derivative is not finite";
      break;
    }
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
    const double largest = clipped_step(out.commands, step.u, b, candidate);
    const bool solved = qp_info.status == solver::SolverStatus::Solved;
    if (!solved) ++info.qp_failures;
    if (!(predicted > settings.tolerance * 1e-2 * info.cost)) {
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
    Trajectory trial = simulate(plant, candidate, lambda);
    info.seconds_simulate += lap();
    const double decrease = out.trajectory.cost - trial.cost;
    const double ratio = decrease / predicted;
    if (decrease > 0.0) {
      out.commands.swap(candidate);
      out.trajectory = std::move(trial);
      info.cost = out.trajectory.cost;
      ++info.accepted;
    }
    radius = next_radius(radius, decrease > 0.0, ratio, largest, range);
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
