#include "semiactive/control/clipped_mpc.hpp"

namespace semiactive::control {

namespace {

// The closed-form optimum of one QP: the authority frozen over the horizon, whatever the preset schedules.
MpcCostSettings frozen(MpcCostSettings cost) {
  cost.scheduling = MpcScheduling::frozen;
  return cost;
}

}  // namespace

ClippedMpc::ClippedMpc(const model::FullCarModel& car, const model::DiscreteModel& discrete,
                       const MpcCostSettings& cost)
    : prediction_(car, discrete, frozen(cost)),
      state_(Eigen::VectorXd::Zero(prediction_.states())),
      h_(Eigen::MatrixXd::Zero(prediction_.variables(), prediction_.variables())),
      g_(Eigen::VectorXd::Zero(prediction_.variables())),
      u_(Eigen::VectorXd::Zero(prediction_.variables())),
      llt_(prediction_.variables()) {}

DampingCommand ClippedMpc::compute(const ControllerInput& input) noexcept {
  DampingCommand command;
  command.damping = prediction_.bounds().nominal;
  model::CornerVector rho;
  const model::CornerVector w = input.road != nullptr ? *input.road : model::CornerVector::Zero();
  if (input.state == nullptr || !w.allFinite() || !prediction_.scheduling(*input.state, rho)) {
    command.fallback = true;
    comfort_filter_.setZero();
    return command;
  }
  // The ideal damper (no valve state): the damping in force is the command.
  prediction_.prediction_state(*input.state, prediction_.bounds().nominal, comfort_filter_, rho, state_);
  prediction_.condense(state_, w, rho, h_, g_);
  llt_.compute(h_);
  if (llt_.info() != Eigen::Success) {
    command.fallback = true;
    comfort_filter_.setZero();
    return command;
  }
  u_ = -g_;
  llt_.solveInPlace(u_);
  command.damping = prediction_.bounds().nominal + u_.head<4>();
  command.fallback = !prediction_.bounds().clamp(command.damping);  // the clipping
  prediction_.advance_comfort_filter(state_, rho, command.damping - prediction_.bounds().nominal, w,
                                     comfort_filter_);
  return command;
}

std::unique_ptr<Controller> make_clipped_mpc(const model::FullCarModel& car,
                                             const model::DiscreteModel& discrete,
                                             const MpcCostSettings& cost) {
  return std::make_unique<ClippedMpc>(car, discrete, cost);
}

}  // namespace semiactive::control
