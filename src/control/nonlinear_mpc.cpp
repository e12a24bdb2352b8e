#include "semiactive/control/nonlinear_mpc.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace semiactive::control {

namespace {

void require(bool ok, const char* key, const std::string& reason) {
  if (!ok) throw std::invalid_argument(std::string(key) + ": " + reason);
}

solver::FmpcSettings fmpc_settings(const NonlinearMpcSettings& s) {
  solver::FmpcSettings f = solver::FmpcSettings::real_time(s.kappa, s.newton_steps);
  // The stage Hessians are Gauss-Newton ones (2 J'J, R lifted by mu I): PSD by construction.
  f.check_convexity = false;
  return f;
}

}  // namespace

NonlinearMpcSettings nmpc_settings(const model::VehicleParameters& vehicle) {
  return NonlinearMpcSettings(damper_prediction("lagged", vehicle, model::ErDamperLaw{}));
}

void check(const NonlinearMpcSettings& s) {
  require(s.horizon >= 2 && s.horizon <= kMaxHorizon, "horizon",
          "must lie in [2, " + std::to_string(kMaxHorizon) + "] periods");
  require(s.substeps >= 1 && s.substeps <= 20, "substeps", "must lie in [1, 20] RK4 steps per period");
  require(std::isfinite(s.tyre_load_weight) && s.tyre_load_weight >= 0.0, "tyre_load_weight",
          "must be finite and >= 0");
  require(std::isfinite(s.step_limit) && s.step_limit > 0.0 && s.step_limit <= 1.0, "step_limit",
          "must lie in (0, 1] (a fraction of c_max - c_min)");
  require(s.newton_steps >= 1 && s.newton_steps <= 50, "newton_steps", "must lie in [1, 50]");
  require(std::isfinite(s.kappa) && s.kappa > 0.0, "kappa", "must be finite and > 0");
  require(std::isfinite(s.preview_noise) && s.preview_noise >= 0.0, "preview_noise",
          "must be finite and >= 0 [m]");
  require(std::isfinite(s.preview_offset_time) && s.preview_offset_time >= 0.0, "preview_offset_time",
          "must be finite and >= 0 [s]");
}

NonlinearMpc::NonlinearMpc(const model::FullCarModel& car, double ts, const NonlinearMpcSettings& settings)
    : settings_((check(settings), settings)),
      prediction_(car, model::DampingBounds::of(car.parameters()), settings.damper, ts, settings.substeps),
      bounds_(prediction_.bounds()),
      n_(settings.horizon),
      step_radius_(settings.step_limit * (bounds_.c_max - bounds_.c_min)),
      plan_(static_cast<std::size_t>(settings.horizon)),
      candidate_(static_cast<std::size_t>(settings.horizon)),
      states_(static_cast<std::size_t>(settings.horizon) + 1),
      road_(model::kCorners, settings.horizon + 1),
      road_over_horizon_(settings.preview, settings.preview_noise, settings.horizon + 1,
                         car.parameters().wheelbase(), ts, settings.preview_offset_time),
      qp_(solver::QpDimensions{.N = settings.horizon, .nx = kPredictionStates, .nu = model::kCorners}),
      fmpc_(qp_.dims, fmpc_settings(settings)) {
  const double samples = static_cast<double>(n_);
  weight_(0) = 1.0 / std::sqrt(samples);
  for (int c = 0; c < model::kCorners; ++c)
    weight_(1 + c) = std::sqrt(settings.tyre_load_weight / (4.0 * samples)) / prediction_.static_load()(c);
  qp_.x0.setZero();
  for (int k = 0; k < n_; ++k) qp_.b[static_cast<std::size_t>(k)].setZero();
  qp_.Q[static_cast<std::size_t>(n_)].setZero();
  qp_.q[static_cast<std::size_t>(n_)].setZero();
  reset();
}

void NonlinearMpc::reset() {
  for (model::CornerVector& u : plan_) u = bounds_.nominal;
  valve_ = prediction_.valve_target(bounds_.nominal);
  road_over_horizon_.reset();
  has_plan_ = false;
}

double NonlinearMpc::simulate(const std::vector<model::CornerVector>& u, bool linearise) noexcept {
  PeriodResiduals r;
  double cost = 0.0, scale = 0.0;
  for (int k = 0; k < n_; ++k) {
    const auto i = static_cast<std::size_t>(k);
    prediction_.period(states_[i], u[i], road_.col(k), road_.col(k + 1), states_[i + 1], r,
                       linearise ? &derivatives_ : nullptr);
    const PeriodResiduals weighted = weight_.transpose().cwiseProduct(r);
    cost += weighted.squaredNorm();
    if (!linearise) continue;
    PeriodResidualJacobian J = derivatives_.output;
    for (int row = 0; row < kPeriodResiduals; ++row) J.row(row) *= weight_(row);
    const auto Jx = J.leftCols<kPredictionStates>();
    const auto Ju = J.rightCols<model::kCorners>();
    qp_.A[i] = derivatives_.A;
    qp_.B[i] = derivatives_.B;
    // Coefficient-wise products: GCC 12 warns falsely in Eigen's AVX-512 row-major GEMV kernel.
    qp_.Q[i].noalias() = 2.0 * Jx.transpose().lazyProduct(Jx);
    qp_.S[i].noalias() = 2.0 * Ju.transpose().lazyProduct(Jx);
    qp_.R[i].noalias() = 2.0 * Ju.transpose().lazyProduct(Ju);
    qp_.q[i].noalias() = 2.0 * Jx.transpose().lazyProduct(weighted);
    qp_.r[i].noalias() = 2.0 * Ju.transpose().lazyProduct(weighted);
    scale = std::max(scale, qp_.R[i].diagonal().maxCoeff());
    for (int c = 0; c < model::kCorners; ++c) {
      qp_.lbu[i](c) = std::max(bounds_.c_min - u[i](c), -step_radius_);
      qp_.ubu[i](c) = std::min(bounds_.c_max - u[i](c), step_radius_);
    }
  }
  if (linearise) {
    // R > 0 for the Riccati recursion: a Levenberg-Marquardt term far below the objective's curvature.
    const double mu = scale > 0.0 ? 1e-6 * scale : 1e-12;
    for (int k = 0; k < n_; ++k) qp_.R[static_cast<std::size_t>(k)].diagonal().array() += mu;
  }
  return cost;
}

DampingCommand NonlinearMpc::compute(const ControllerInput& input) noexcept {
  DampingCommand out;
  const model::CornerVector w = input.road != nullptr ? *input.road : model::CornerVector::Zero();
  // The plan of the last period shifted by one period, its last command held.
  if (has_plan_) {
    std::rotate(plan_.begin(), plan_.begin() + 1, plan_.end());
    plan_.back() = plan_[plan_.size() - 2];
  }
  // The front road's history keeps one column a period, a period whose estimate fails included.
  road_over_horizon_.record(w);
  const bool finite_input = input.state != nullptr && input.state->allFinite() && w.allFinite();
  bool ok = finite_input;
  if (ok) {
    states_[0].head<model::kStates>() = *input.state;
    states_[0].tail<model::kCorners>() = valve_;
    road_over_horizon_.predict(input, w, road_);
    const double shifted = simulate(plan_, true);
    const solver::FmpcInfo info = fmpc_.solve(qp_);
    out.solver_iterations = info.iterations;
    ok = std::isfinite(shifted) && solver::usable_as_command(info.status);
    if (ok) {
      const solver::OcpQpSolution& step = fmpc_.solution();
      for (int k = 0; k < n_; ++k) {
        const auto i = static_cast<std::size_t>(k);
        candidate_[i] = (plan_[i] + step.u[i]).cwiseMax(bounds_.c_min).cwiseMin(bounds_.c_max);
      }
      const double trial = simulate(candidate_, false);
      // Globalisation: the step is kept only where the simulated cost falls.
      if (std::isfinite(trial) && trial < shifted) plan_.swap(candidate_);
    }
  }
  model::CornerVector command = plan_[0];
  if (!ok || !command.allFinite()) {
    out.fallback = true;
    if (!command.allFinite()) {
      for (model::CornerVector& u : plan_) u = bounds_.nominal;
      command = bounds_.nominal;
    }
  }
  command = command.cwiseMax(bounds_.c_min).cwiseMin(bounds_.c_max);
  has_plan_ = true;
  valve_ = prediction_.advance_valve(valve_, command);
  if (!valve_.allFinite()) valve_ = prediction_.valve_target(command);
  out.damping = command;
  return out;
}

std::unique_ptr<Controller> make_nonlinear_mpc(const model::FullCarModel& car, double ts,
                                               const NonlinearMpcSettings& settings) {
  return std::make_unique<NonlinearMpc>(car, ts, settings);
}

}  // namespace semiactive::control
