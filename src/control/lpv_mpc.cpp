#include "semiactive/control/lpv_mpc.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace semiactive::control {

LpvMpcSettings lpv_mpc_settings(const model::VehicleParameters& vehicle, std::string_view tuning) {
  return {.cost = tuning_preset(tuning, vehicle),
          .damper = damper_prediction("lagged", vehicle, model::ErDamperLaw{})};
}

MpcFormulation formulation_of(LpvMpcMethod method, bool blocked) noexcept {
  const bool stagewise = method == LpvMpcMethod::stagewise || (method == LpvMpcMethod::accurate && !blocked);
  return stagewise ? MpcFormulation::stagewise : MpcFormulation::condensed;
}

solver::SolveMode mode_of(LpvMpcMethod method) noexcept {
  return method == LpvMpcMethod::accurate ? solver::SolveMode::accurate : solver::SolveMode::real_time;
}

LpvMpc::LpvMpc(const model::FullCarModel& car, const model::DiscreteModel& discrete, LpvMpcSettings settings)
    : settings_(std::move(settings)),
      prediction_(car, discrete, settings_.cost, settings_.damper),
      qp_solver_(make_mpc_qp_solver(prediction_, formulation_of(settings_.method, prediction_.blocked()),
                                    mode_of(settings_.method), settings_.solver)),
      passive_(model::DampingBounds::of(car.parameters()).nominal),
      valve_(passive_),
      state_(Eigen::VectorXd::Zero(prediction_.states())),
      road_(RoadSequence::Zero(4, prediction_.horizon())),
      road_over_horizon_(settings_.preview, settings_.preview_noise, prediction_.horizon(),
                         car.parameters().wheelbase(), discrete.ts, settings_.preview_offset_time),
      schedule_(SchedulingSequence::Zero(4, prediction_.horizon())),
      scratch_(Eigen::VectorXd::Zero(prediction_.states())),
      scratch_next_(Eigen::VectorXd::Zero(prediction_.states())) {}

std::vector<QpCapture> LpvMpc::make_qp_captures(std::vector<std::int64_t> steps) const {
  std::sort(steps.begin(), steps.end());
  steps.erase(std::unique(steps.begin(), steps.end()), steps.end());
  std::vector<QpCapture> captures;
  if (steps.empty()) return captures;
  const solver::OcpQp qp = prediction_.make_qp();
  for (std::int64_t k : steps) captures.push_back({k, qp, solver::OcpQpSolution(qp.dims), {}, false});
  return captures;
}

void LpvMpc::reset() {
  has_warm_ = false;
  road_over_horizon_.reset();
  qp_solver_->reset();
  step_ = 0;
  valve_ = passive_;
  comfort_filter_.setZero();
}

DampingCommand LpvMpc::fail(DampingCommand command) noexcept {
  command.damping = passive_;
  command.fallback = true;
  has_warm_ = false;
  return command;
}

DampingCommand LpvMpc::compute(const ControllerInput& input) noexcept {
  const DampingCommand command = solve(input);
  if (command.fallback) {
    comfort_filter_.setZero();  // no estimate to filter: restart from rest
  } else {
    prediction_.advance_comfort_filter(state_, rho_, command.damping - prediction_.bounds().nominal,
                                       road_.col(0), comfort_filter_);
  }
  prediction_.advance_valve(valve_, command.damping);
  return command;
}

DampingCommand LpvMpc::solve(const ControllerInput& input) noexcept {
  DampingCommand command;
  const std::int64_t step = step_++;
  const model::CornerVector w = input.road != nullptr ? *input.road : model::CornerVector::Zero();
  // The front road's history keeps one column a period, a period whose estimate fails included.
  road_over_horizon_.record(w);
  if (input.state == nullptr) return fail(command);
  const model::StateVector& x = *input.state;
  if (!w.allFinite() || !prediction_.scheduling(x, rho_)) return fail(command);
  prediction_.prediction_state(x, valve_, comfort_filter_, rho_, state_);
  road_over_horizon_.predict(input, w, road_);
  if (prediction_.settings().scheduling == MpcScheduling::predicted && has_warm_) {
    prediction_.schedule_along_plan(state_, qp_solver_->plan(), road_, schedule_, scratch_, scratch_next_);
  } else {
    schedule_.colwise() = rho_;
  }
  report_ = qp_solver_->solve(state_, road_, schedule_, has_warm_);
  command.solver_iterations = report_.iterations;
  if (!solver::usable_as_command(report_.status)) return fail(command);
  command.damping = prediction_.bounds().nominal + qp_solver_->plan().head<4>();
  if (!command.damping.allFinite()) return fail(command);
  prediction_.bounds().clamp(command.damping);
  has_warm_ = true;
  capture(step);
  return command;
}

void LpvMpc::capture(std::int64_t step) noexcept {
  for (QpCapture& c : captures_) {
    if (c.step != step || c.captured) continue;
    qp_solver_->stagewise_form(state_, road_, schedule_, c.qp, c.solution, c.info);
    c.captured = true;
  }
}

std::unique_ptr<Controller> make_lpv_mpc(const model::FullCarModel& car, const model::DiscreteModel& discrete,
                                         LpvMpcSettings settings) {
  return std::make_unique<LpvMpc>(car, discrete, std::move(settings));
}

}  // namespace semiactive::control
