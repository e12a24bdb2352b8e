#pragma once
/// `clipped-mpc`: the analytical clipped MPC (Giorgetti et al. 2006) on the LPV cost of
/// mpc_prediction_model.hpp: the unconstrained minimiser of the same QP in closed form,
///   U* = -H(rho)^{-1} g(rho, x, w)   (condensed, 4N variables, Cholesky),
/// then its first move clipped to the box: c = clamp(c_nom + delta_c*_0, c_min, c_max). The authority is
/// frozen over the horizon (the cost's `scheduling` is not read) and the road held at its estimate.
/// Real-time law: no allocation, no exception. Fallback (nominal, fallback = true) on NaN/Inf in the
/// estimate or a failed factorisation.
#include <memory>

#include "semiactive/control/controller.hpp"
#include "semiactive/control/mpc_prediction_model.hpp"

namespace semiactive::control {

class ClippedMpc final : public Controller {
 public:
  ClippedMpc(const model::FullCarModel& car, const model::DiscreteModel& discrete,
             const MpcCostSettings& cost);
  std::string_view name() const override { return "clipped-mpc"; }
  void reset() override { comfort_filter_.setZero(); }
  DampingCommand compute(const ControllerInput& input) noexcept override;

  const MpcPredictionModel& prediction() const noexcept { return prediction_; }
  /// The unconstrained minimiser U* (4N) of the last compute().
  const Eigen::VectorXd& unconstrained_solution() const noexcept { return u_; }

 private:
  MpcPredictionModel prediction_;
  Eigen::VectorXd state_;  // prediction state
  model::CornerVector comfort_filter_ =
      model::CornerVector::Zero();  // W_k filter of the predicted acceleration
  Eigen::MatrixXd h_;
  Eigen::VectorXd g_, u_;
  Eigen::LLT<Eigen::MatrixXd> llt_;
};

std::unique_ptr<Controller> make_clipped_mpc(const model::FullCarModel& car,
                                             const model::DiscreteModel& discrete,
                                             const MpcCostSettings& cost);

}  // namespace semiactive::control
