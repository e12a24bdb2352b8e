#pragma once
/// The LPV MPC of the four dampers (the product's controller): the QP of mpc_prediction_model.hpp, solved
/// through the one interface of mpc_qp_solver.hpp,
///   - `lpv-mpc`:       real time (fixed barrier weight, at most `newton_steps` Newton steps, warm
///                      start). `formulation = "condensed"` (default): the condensed QP (40 variables,
///                      CondensedMpcQpSolver, the faster one, docs/mpc.md), `relative_kappa` (key `kappa`);
///                      `formulation = "stagewise"`: the OcpQp in FMPC real-time mode
///                      (StagewiseMpcQpSolver), barrier weight `stagewise_kappa` (MpcSolverSettings);
///   - `lpv-mpc-exact`: the same QP solved to `tolerance`: stage-wise by FMPC's accurate mode, or with
///                      input blocking (`input_blocks` < `horizon`, which needs the condensed form) by
///                      the condensed barrier path.
/// Command c = c_nom + delta_c[0]; the next period is warm started with the solution shifted by one period
/// (with input blocking: the one-period blocks shift, the longer ones are kept). Whether a solve's move
/// may be applied is solver::usable_as_command of its status, whatever the formulation.
///
/// Road over the horizon (`preview`):
///   - "none": held at the current estimate (the slides);
///   - "wheelbase": the rear wheels meet the road the front wheels met L / v earlier, so the rear road
///     over the horizon is the history of the front estimates (no extra sensor); the front is held;
///   - "look-ahead": a road sensor ahead of the front axle (ControllerInput::preview) gives the road of
///     every wheel over the horizon.
/// A previewed profile is used for its changes only, added to the current estimate of each wheel's road,
/// so an offset between the sensor (or the front wheels' estimate) and the estimator does not bias the
/// prediction. Without the speed, or a sensor reading too short for the horizon, the road is held.
///
/// The damper: the prediction is of the damper the law drives (`damper`, control/damper_prediction.hpp): its
/// valve lag as the state of the damping in force and its force law. The law knows the damping in force
/// the way an ECU does without a current sensor: its valve model, fed with the commands it gave.
///
/// Fallback (nominal damping, fallback = true, next solve cold): no state, NaN/Inf in the state or road
/// estimate, a status not usable as a command (bad data, numerical failure), or a non-finite first move.
///
/// Recording: the law copies the QP of chosen control steps into buffers its recorder made at set-up
/// (record_into, control/qp_capture.hpp): no allocation and no I/O in compute(). Writing them as files is
/// the recorder's, a layer up (io/qp_dump_recorder.hpp: keys `dump_steps`, `dump_dir`).
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "semiactive/control/controller.hpp"
#include "semiactive/control/mpc_prediction_model.hpp"
#include "semiactive/control/mpc_qp_solver.hpp"
#include "semiactive/control/qp_capture.hpp"
#include "semiactive/control/road_over_horizon.hpp"
#include "semiactive/solver/ocp_qp.hpp"

namespace semiactive::control {

/// How the QP is solved: the law's name and, for lpv-mpc, key `formulation`.
enum class LpvMpcMethod {
  condensed,  ///< lpv-mpc, "condensed" (default): the condensed QP in real time
  stagewise,  ///< lpv-mpc, "stagewise": the stage-wise QP in real time (one move per period)
  accurate,   ///< lpv-mpc-exact: the stage-wise QP solved accurately (input blocking: the condensed one)
};

/// The formulation and mode of a method for a prediction with or without input blocking.
MpcFormulation formulation_of(LpvMpcMethod method, bool blocked) noexcept;
solver::SolveMode mode_of(LpvMpcMethod method) noexcept;

/// The settings of lpv-mpc and lpv-mpc-exact. No default: the cost is a named preset (tuning_preset);
/// lpv_mpc_settings() gives what the law has by name.
struct LpvMpcSettings {
  MpcCostSettings cost;
  MpcSolverSettings solver = {};
  LpvMpcMethod method = LpvMpcMethod::condensed;
  RoadPreviewKind preview = RoadPreviewKind::wheelbase;  ///< key `preview`
  /// The sensor's noise the look-ahead profile is smoothed for [m] (control/road_preview_smoother.hpp), >= 0.
  double preview_noise = 0.0;
  /// The time constant of the look-ahead profile's level [s] (control/road_over_horizon.hpp), >= 0: the
  /// road under the wheels is the sensor's faster than that, the estimator's slower.
  double preview_offset_time = kPreviewOffsetTime;
  DamperPrediction damper = {};  ///< key `damper_model`
};

/// lpv-mpc's trust region by its preview (MpcSolverSettings::step_limit): half the damping range a period
/// with the look-ahead sensor, whose plan knows the road it meets (the region keeps the estimate's noise
/// out of the commands: the study's class A road 67.4 % of the gap to the limit at passive's road holding
/// against 66.3 %, class C 76.3 against 75.5 %); none without it, where a bump the plan did not see needs
/// the whole range at once (the bumps' W_k 5.6 % higher with the region, docs/mpc.md).
inline constexpr double kLookAheadStepLimit = 0.5;
constexpr double default_step_limit(RoadPreviewKind preview) noexcept {
  return preview == RoadPreviewKind::look_ahead ? kLookAheadStepLimit : 1.0;
}

/// The settings lpv-mpc has by name (`semiactive simulate --controller lpv-mpc`, the C interface and Python
/// without a table): the cost of the preset `tuning` (kRealtimeMpcTuning unless named), the solver's
/// defaults, the condensed formulation, the wheelbase preview (the speed from the input: the road held
/// without one), and the car's own valve lag as the damper prediction
/// (damper_model "lagged"; a scenario's law predicts its plant's damper instead).
LpvMpcSettings lpv_mpc_settings(const model::VehicleParameters& vehicle,
                                std::string_view tuning = kRealtimeMpcTuning);

class LpvMpc final : public Controller {
 public:
  /// Allocates everything (QP, solver, warm start). Throws std::invalid_argument on bad settings.
  LpvMpc(const model::FullCarModel& car, const model::DiscreteModel& discrete, LpvMpcSettings settings);
  LpvMpc(const LpvMpc&) = delete;
  LpvMpc& operator=(const LpvMpc&) = delete;

  std::string_view name() const override {
    return settings_.method == LpvMpcMethod::accurate ? "lpv-mpc-exact" : "lpv-mpc";
  }
  /// Forgets the warm start and restarts the step count (the captures are left to their recorder).
  void reset() override;
  /// Real-time path: no allocation, no exception.
  DampingCommand compute(const ControllerInput& input) noexcept override;

  /// Buffers for the QPs of control steps `steps` (duplicates dropped), sized for this law's QP (allocates:
  /// set-up only).
  std::vector<QpCapture> make_qp_captures(std::vector<std::int64_t> steps) const;
  /// From now on, the QP of each capture's step is copied into it when that step is solved (and the
  /// capture is not holding an earlier copy). The buffers are the caller's: they must outlive the law's
  /// use of them (an empty span detaches them).
  void record_into(std::span<QpCapture> captures) noexcept { captures_ = captures; }

  const LpvMpcSettings& settings() const noexcept { return settings_; }
  const MpcPredictionModel& prediction() const noexcept { return prediction_; }
  /// The QP solver (CondensedMpcQpSolver or StagewiseMpcQpSolver) and the report of its last solve.
  const MpcQpSolver& qp_solver() const noexcept { return *qp_solver_; }
  const MpcSolveReport& report() const noexcept { return report_; }
  /// The plan of the last compute(): the block moves delta_c (4B) [N s/m], whichever the formulation.
  const Eigen::VectorXd& plan() const noexcept { return qp_solver_->plan(); }
  bool condensed() const noexcept { return qp_solver_->formulation() == MpcFormulation::condensed; }
  /// The road sequence of the last compute() (4 x N) [m].
  const RoadSequence& road_sequence() const noexcept { return road_; }
  const model::CornerVector& scheduling() const noexcept { return rho_; }  ///< phi of the last step [m/s]
  /// phi over the horizon of the last step (4 x N) [m/s]: equal columns with frozen scheduling.
  const SchedulingSequence& schedule() const noexcept { return schedule_; }
  /// The prediction state of the last step (MpcPredictionModel::states()).
  const Eigen::VectorXd& prediction_state() const noexcept { return state_; }
  /// The damping in force as the law's valve model has it, at the start of the next period [N s/m].
  const model::CornerVector& damping_in_force() const noexcept { return valve_; }

 private:
  DampingCommand solve(const ControllerInput& input) noexcept;
  DampingCommand fail(DampingCommand command) noexcept;
  void capture(std::int64_t step) noexcept;

  LpvMpcSettings settings_;
  MpcPredictionModel prediction_;
  std::unique_ptr<MpcQpSolver> qp_solver_;  // of prediction_
  MpcSolveReport report_;
  model::CornerVector rho_ = model::CornerVector::Zero();
  model::CornerVector passive_;  // the vehicle's nominal damping: the fallback [N s/m]
  model::CornerVector valve_;    // damping in force [N s/m]
  model::CornerVector comfort_filter_ =
      model::CornerVector::Zero();  // W_k filter of the predicted acceleration
  Eigen::VectorXd state_;           // prediction state
  RoadSequence road_;
  RoadOverHorizon road_over_horizon_;       // fills road_
  SchedulingSequence schedule_;             // phi over the horizon
  Eigen::VectorXd scratch_, scratch_next_;  // the plan's states when scheduling along it
  bool has_warm_ = false;
  std::int64_t step_ = 0;
  std::span<QpCapture> captures_;  // the recorder's buffers (record_into)
};

std::unique_ptr<Controller> make_lpv_mpc(const model::FullCarModel& car, const model::DiscreteModel& discrete,
                                         LpvMpcSettings settings);

}  // namespace semiactive::control
