#include "semiactive/control/lpv_mpc.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "semiactive/solver/ocp_qp_json.hpp"

namespace semiactive::control {

namespace {

solver::FmpcSettings fmpc_settings(const LpvMpcSettings& s) {
  if (s.method == LpvMpcMethod::exact) return solver::FmpcSettings::accurate(s.solver.tolerance);
  // The stage Hessians are sums of squares: PSD by construction (mpc_prediction_model_test checks it),
  // and rank deficient, which the solver's check (Schur complement Q - S'R^-1 S, one eigen-decomposition
  // per stage) accepts. S and R change with rho every period, so the check would run in every solve;
  // the real-time path skips it (R > 0 is still checked), the accurate yardstick keeps it.
  solver::FmpcSettings f = solver::FmpcSettings::real_time(s.solver.stagewise_kappa, s.solver.newton_steps);
  f.check_convexity = false;
  return f;
}

Eigen::VectorXd repeat(const model::CornerVector& v, int n) {
  return v.replicate(n, 1);
}

CondensedBarrierSettings condensed_settings(const LpvMpcSettings& s) {
  CondensedBarrierSettings c;
  c.kappa = s.solver.kappa;
  c.newton_steps = s.solver.newton_steps;
  c.gap_fraction = s.solver.gap_fraction;
  if (s.method == LpvMpcMethod::exact) {  // each barrier problem of the path solved to convergence
    c.newton_steps = 100;
    c.gap_fraction = 0.0;
    c.tolerance = 1e-13;
  }
  return c;
}

// The barrier path of the accurate condensed mode: kappa = 1e-2, 1e-3, ..., 1e-10.
constexpr double kPathStart = 1e-2, kPathEnd = 1e-10;

// Linear interpolation in a ring buffer of columns: the value `back` periods before the newest one.
template <typename Ring>
Eigen::Vector2d ring_at(const Ring& ring, std::int64_t count, double back) noexcept {
  const double b = std::fmin(std::fmax(back, 0.0), static_cast<double>(count - 1));
  const auto i0 = static_cast<std::int64_t>(std::floor(b));
  const std::int64_t i1 = std::min<std::int64_t>(i0 + 1, count - 1);
  const double f = b - static_cast<double>(i0);
  auto column = [&](std::int64_t back_index) {
    return ring.col(static_cast<Eigen::Index>((count - 1 - back_index) % ring.cols()));
  };
  return (1.0 - f) * column(i0) + f * column(i1);
}

}  // namespace

LpvMpc::LpvMpc(const model::FullCarModel& car, const model::DiscreteModel& discrete, LpvMpcSettings settings)
    : settings_(std::move(settings)),
      prediction_(car, discrete, settings_.cost),
      qp_(prediction_.make_qp()),
      solver_(qp_.dims, fmpc_settings(settings_)),
      warm_(qp_.dims),
      condensed_(repeat(prediction_.lower(), prediction_.blocks()),
                 repeat(prediction_.upper(), prediction_.blocks()), condensed_settings(settings_)),
      h_(Eigen::MatrixXd::Zero(prediction_.variables(), prediction_.variables())),
      g_(Eigen::VectorXd::Zero(prediction_.variables())),
      u_(Eigen::VectorXd::Zero(prediction_.variables())),
      road_(RoadSequence::Zero(4, prediction_.horizon())),
      front_history_(Eigen::Matrix<double, 2, kWheelbaseHistory>::Zero()) {
  if (prediction_.blocked() && settings_.method == LpvMpcMethod::stagewise)
    throw std::invalid_argument(
        "formulation: \"stagewise\" has one move per period; input blocking (input_blocks < horizon) needs "
        "\"condensed\"");
  std::vector<std::int64_t> steps = settings_.dump.steps;
  std::sort(steps.begin(), steps.end());
  steps.erase(std::unique(steps.begin(), steps.end()), steps.end());
  for (std::int64_t k : steps) dumps_.push_back({k, qp_, warm_, {}, false, false});
}

LpvMpc::~LpvMpc() {
  try {
    write_dumps();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: QP dump failed: %s\n", std::string(name()).c_str(), e.what());
  }
}

void LpvMpc::reset() {
  write_dumps();
  for (Dump& d : dumps_) d.captured = d.written = false;
  has_warm_ = false;
  u_.setZero();
  step_ = 0;
  history_count_ = 0;
}

void LpvMpc::write_dumps() {
  for (Dump& d : dumps_) {
    if (!d.captured || d.written) continue;
    const std::filesystem::path dir(settings_.dump.directory);
    std::filesystem::create_directories(dir);
    char stem[64];
    std::snprintf(stem, sizeof stem, "%s-step-%06lld", std::string(name()).c_str(),
                  static_cast<long long>(d.step));
    solver::write_ocp_qp(d.qp, dir / (std::string(stem) + ".json"));
    std::ofstream out(dir / (std::string(stem) + ".solution.json"));
    out << solver::solution_to_json(d.qp, d.solution, d.info).dump(2) << '\n';
    if (!out)
      throw std::runtime_error("cannot write " + (dir / (std::string(stem) + ".solution.json")).string());
    d.written = true;
  }
}

DampingCommand LpvMpc::fail(DampingCommand command) noexcept {
  command.damping = prediction_.bounds().nominal;
  command.fallback = true;
  has_warm_ = false;
  return command;
}

DampingCommand LpvMpc::compute(const ControllerInput& input) noexcept {
  DampingCommand command;
  const std::int64_t step = step_++;
  if (input.state == nullptr) return fail(command);
  const model::StateVector& x = *input.state;
  const model::CornerVector w = input.road != nullptr ? *input.road : model::CornerVector::Zero();
  if (!w.allFinite() || !prediction_.scheduling(x, rho_)) return fail(command);
  predict_road(input, w);
  const bool ok = condensed() ? solve_condensed(x, command) : solve_stagewise(x, command);
  if (!ok) return fail(command);
  command.damping = prediction_.bounds().nominal + u_.head<4>();
  if (!command.damping.allFinite()) return fail(command);
  prediction_.bounds().clamp(command.damping);
  has_warm_ = true;
  capture(step, x);
  return command;
}

void LpvMpc::predict_road(const ControllerInput& input, const model::CornerVector& w) noexcept {
  road_.colwise() = w;
  const int n = prediction_.horizon();
  switch (settings_.preview) {
    case RoadPreviewKind::none:
      return;
    case RoadPreviewKind::wheelbase: {
      front_history_.col(static_cast<Eigen::Index>(history_count_ % kWheelbaseHistory)) = w.head<2>();
      ++history_count_;
      const double v = input.speed_mps;
      if (!(std::isfinite(v) && v > 0.0)) return;
      // The rear wheels reach the road the front ones are on now after L / v: delay in periods.
      const double delay = prediction_.car().parameters().wheelbase() / (v * prediction_.discrete().ts);
      // Not driven far enough yet, or slower than the history reaches.
      if (delay >= static_cast<double>(std::min<std::int64_t>(history_count_, kWheelbaseHistory - 1))) return;
      const Eigen::Vector2d at_rear_now = ring_at(front_history_, history_count_, delay);
      for (int j = 1; j < n; ++j) {
        const double back = delay - j;  // periods before now when the front was where the rear is at j
        const Eigen::Vector2d front_then =
            back > 0.0 ? ring_at(front_history_, history_count_, back) : w.head<2>();
        road_.col(j).tail<2>() = w.tail<2>() + (front_then - at_rear_now);
      }
      return;
    }
    case RoadPreviewKind::look_ahead: {
      const RoadPreview* p = input.preview;
      if (p == nullptr || p->periods < n || !p->heights.leftCols(n).allFinite()) return;
      for (int j = 1; j < n; ++j) road_.col(j) = w + (p->heights.col(j) - p->heights.col(0));
      return;
    }
  }
}

bool LpvMpc::solve_condensed(const model::StateVector& x, DampingCommand& command) noexcept {
  prediction_.condense(x, road_, rho_, h_, g_);
  const std::vector<int>& lengths = prediction_.block_lengths();
  if (has_warm_) {
    // Shift by one period: a one-period block takes the next block's move; a longer block, which the
    // next period still mostly covers, keeps its own.
    for (std::size_t b = 0; b + 1 < lengths.size(); ++b) {
      if (lengths[b] == 1)
        u_.segment<4>(4 * static_cast<Eigen::Index>(b)) = u_.segment<4>(4 * static_cast<Eigen::Index>(b + 1));
    }
  } else {
    u_.setZero();  // nominal damping (inside the box: c_min < c_nom < c_max)
  }
  if (settings_.method != LpvMpcMethod::exact) {
    condensed_info_ = condensed_.solve(h_, g_, u_);
    command.solver_iterations = condensed_info_.iterations;
    return condensed_info_.ok;
  }
  int iterations = 0;
  for (double kappa = kPathStart; kappa >= 0.5 * kPathEnd; kappa *= 0.1) {
    condensed_info_ = condensed_.solve(h_, g_, u_, kappa);
    iterations += condensed_info_.iterations;
    if (!condensed_info_.ok) break;
  }
  condensed_info_.iterations = iterations;
  command.solver_iterations = iterations;
  return condensed_info_.ok;
}

bool LpvMpc::solve_stagewise(const model::StateVector& x, DampingCommand& command) noexcept {
  prediction_.update(qp_, x, road_, rho_);
  // Accurate mode starts cold: warm-starting FMPC's primal-dual mode with the shifted duals ends at
  // the iteration limit (reported to the solver's owner); the real-time mode warm starts.
  // The scheduling rewrites B, S and R (and the vectors) each period; A and Q are those of make_qp().
  solver::MatrixChanges scheduled = solver::MatrixChanges::none();
  scheduled.B = scheduled.S = scheduled.R = true;
  info_ = has_warm_ && settings_.method != LpvMpcMethod::exact ? solver_.solve(qp_, warm_, scheduled)
                                                               : solver_.solve(qp_, scheduled);
  command.solver_iterations = info_.iterations;
  if (!solver::usable_as_command(info_.status)) return false;
  const solver::OcpQpSolution& solution = solver_.solution();
  for (int k = 0; k < prediction_.horizon(); ++k) u_.segment<4>(4 * k) = solution.u[k].head<4>();
  warm_ = solution;  // same sizes: no allocation
  warm_.shift();
  return true;
}

void LpvMpc::capture(std::int64_t step, const model::StateVector& x) noexcept {
  for (Dump& d : dumps_) {
    if (d.step != step || d.captured) continue;
    if (condensed()) {  // the stage-wise form of the QP just solved, and the plan simulated through it
      prediction_.update(qp_, x, road_, rho_);
      d.solution.x[0] = qp_.x0;
      const std::vector<int>& lengths = prediction_.block_lengths();
      for (int k = 0, b = 0, left = lengths[0]; k < prediction_.horizon(); ++k) {
        if (left == 0) left = lengths[static_cast<std::size_t>(++b)];
        --left;
        d.solution.u[k] = u_.segment<4>(4 * b);
        d.solution.x[k + 1].noalias() = qp_.A[k] * d.solution.x[k];
        d.solution.x[k + 1].noalias() += qp_.B[k] * d.solution.u[k];
        d.solution.x[k + 1] += qp_.b[k];
      }
      d.solution.has_duals = false;
      d.info = {};
      d.info.status = solver::SolverStatus::IterationLimit;
      d.info.iterations = condensed_info_.iterations;
      d.info.objective = solver::objective(qp_, d.solution);
    } else {
      d.solution = solver_.solution();
      d.info = info_;
    }
    d.qp = qp_;  // same sizes: element-wise copies, no allocation
    d.captured = true;
  }
}

std::unique_ptr<Controller> make_lpv_mpc(const model::FullCarModel& car, const model::DiscreteModel& discrete,
                                         LpvMpcSettings settings) {
  return std::make_unique<LpvMpc>(car, discrete, std::move(settings));
}

}  // namespace semiactive::control
