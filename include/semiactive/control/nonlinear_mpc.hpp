#pragma once
/// Nonlinear MPC by real-time iteration (`nmpc`): the damping commands of the next N periods that minimise
///
///   J = 1/N sum_{k=1..N} [ a_k^2 + lambda / 4 sum_c (F_dyn,c,k / F_static,c)^2 ]
///
/// (a: heave acceleration [m/s^2] at the end of period k, F_dyn: dynamic tyre load), predicted by the car
/// with the damper it has (control/nonlinear_prediction.hpp: the valve's lag and the damper's force law, not
/// frozen: the force follows the predicted deflection and rate). Each period is one Gauss-Newton step
/// (Diehl's real-time iteration): the last plan shifted by one period is simulated from the current estimate,
/// linearised along its trajectory, and the LQ problem over its N stages (18 states, 4 inputs) solved by
/// FMPC's real-time mode with the command bounds and a box on the step; the step is kept when the simulated
/// cost falls, else the shifted plan is. Each period the plan improves by one such step, so the iterations
/// are spread over time while the problem moves slowly.
///
/// Real time: all memory is sized by the constructor; compute() simulates the horizon twice (with and
/// without derivatives), runs one LQ solve of at most `newton_steps` Newton steps and never allocates. It
/// falls back to the shifted plan's first command (the nominal damping before a plan exists) when a number
/// is not finite or FMPC fails, and says so.
#include <memory>
#include <string_view>
#include <vector>

#include "semiactive/control/controller.hpp"
#include "semiactive/control/damper_prediction.hpp"
#include "semiactive/control/lpv_mpc.hpp"
#include "semiactive/control/nonlinear_prediction.hpp"
#include "semiactive/control/road_over_horizon.hpp"
#include "semiactive/model/damping_bounds.hpp"
#include "semiactive/solver/fmpc_solver.hpp"

namespace semiactive::control {

/// The settings of nmpc. No default: the damper it predicts comes from the car (nmpc_settings() gives what
/// the law has by name).
struct NonlinearMpcSettings {
  explicit NonlinearMpcSettings(const DamperPrediction& predicted) : damper(predicted) {}
  int horizon = 80;               ///< N [periods], in [2, kMaxHorizon]
  int substeps = 1;               ///< RK4 steps per period of the prediction, in [1, 20]
  double tyre_load_weight = 1.0;  ///< lambda [(m/s^2)^2], >= 0
  /// The largest change of a command of the plan per iteration, as a fraction of c_max - c_min, in (0, 1].
  double step_limit = 0.1;
  int newton_steps = 5;  ///< FMPC real-time Newton steps per period, in [1, 50]
  double kappa = 1e-3;   ///< FMPC's barrier weight (its scaled objective units), > 0
  /// "wheelbase" (default: no sensor, the speed from the input): the rear wheels' road from the front's
  /// history; "none": the road held; "look-ahead": the sensor's.
  RoadPreviewKind preview = RoadPreviewKind::wheelbase;
  /// The sensor's noise the look-ahead profile is smoothed for [m] (control/road_preview_smoother.hpp), >= 0.
  double preview_noise = 0.0;
  /// The time constant of the look-ahead profile's level [s] (control/road_over_horizon.hpp), >= 0.
  double preview_offset_time = kPreviewOffsetTime;
  DamperPrediction damper;  ///< the damper the law predicts
};

/// The settings nmpc has by name (`semiactive simulate --controller nmpc`, the C interface and Python without
/// a table): the defaults above (the wheelbase preview) and the car's own valve lag on the linear force law
/// (damper_model "lagged"; a scenario's law predicts its plant's damper instead).
NonlinearMpcSettings nmpc_settings(const model::VehicleParameters& vehicle);

/// Throws std::invalid_argument naming the setting ("horizon: must ...").
void check(const NonlinearMpcSettings& settings);

class NonlinearMpc final : public Controller {
 public:
  NonlinearMpc(const model::FullCarModel& car, double ts, const NonlinearMpcSettings& settings);
  std::string_view name() const override { return "nmpc"; }
  void reset() override;
  DampingCommand compute(const ControllerInput& input) noexcept override;

  const NonlinearMpcSettings& settings() const noexcept { return settings_; }
  /// The plan of the last period: N commands [N s/m].
  const std::vector<model::CornerVector>& plan() const noexcept { return plan_; }
  /// The road of the last compute() over the horizon, 4 x (N + 1) [m] (column k at t + k Ts).
  const Eigen::Matrix<double, model::kCorners, Eigen::Dynamic>& road_sequence() const noexcept {
    return road_;
  }

 private:
  /// Simulates the plan `u` from X_0 over the road; writes the trajectory and returns J; the derivatives
  /// into the LQ problem when `linearise`.
  double simulate(const std::vector<model::CornerVector>& u, bool linearise) noexcept;

  NonlinearMpcSettings settings_;
  NonlinearPrediction prediction_;
  model::DampingBounds bounds_;
  int n_;
  double step_radius_;                                 ///< step_limit (c_max - c_min) [N s/m]
  Eigen::Matrix<double, 1, kPeriodResiduals> weight_;  ///< residual weights
  std::vector<model::CornerVector> plan_, candidate_;
  std::vector<PredictionState> states_;
  Eigen::Matrix<double, model::kCorners, Eigen::Dynamic> road_;  ///< 4 x (N + 1)
  RoadOverHorizon road_over_horizon_;                            // fills road_
  solver::OcpQp qp_;
  solver::FmpcSolver fmpc_;
  PeriodDerivatives derivatives_;
  model::CornerVector valve_;  ///< the law's model of its valve state
  bool has_plan_ = false;
};

std::unique_ptr<Controller> make_nonlinear_mpc(const model::FullCarModel& car, double ts,
                                               const NonlinearMpcSettings& settings);

}  // namespace semiactive::control
