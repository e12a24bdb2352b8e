#pragma once
/// The LPV prediction model and the cost of the MPC laws (docs/mpc.md).
///
/// The damper force is F = c_lin z_def_dot + (c - c_lin) phi (control/damper_prediction.hpp): the part
/// linear in the state sits in the car's A, the command's authority phi (4, m/s: the deflection rate for
/// the ideal damper, the ER damper's tanh force per unit damping) is read from the state estimate at step k
/// and frozen over the horizon (the scheduling). The inputs are delta_c (4, N s/m, the commanded damping
/// beyond nominal per corner), the held force inputs v = diag(phi) (delta_c + c_nom - c_lin), and the road
/// w_j (4, m) under the wheels over period j is a given sequence (held at the current estimate without
/// preview). Without valve lag the prediction state is the car's x (14):
///
///   x[j+1] = Ad x[j] + B1d w_j + B2d v_j,   j = 0..N-1,   c_min - c_nom <= delta_c[j] <= c_max - c_nom;
///
/// with a valve of time constant tau the damping in force lags the command. With phi frozen over the horizon
/// so does its force beyond the linear part, f = diag(phi) (c - c_lin): f_dot = (v - f) / tau. The
/// prediction state is then [x; f] (18), discretised exactly with the car (f[0] from the valve's damping
/// now), and the comfort term sees the force the valve gives, not the one commanded.
///
/// Under a schedule that moves over the horizon (scheduling = "predicted") phi changes sign with the
/// deflection rate, and the force turns with it at once: what lags is the damping, not the force
/// (moving_valve()). The valve's slot of the state then holds the lagged damping beyond c_lin, d, with
/// d[j+1] = a d[j] + (1 - a) (delta_c[j] + c_nom - c_lin), a = exp(-Ts / tau), and the car over period j
/// sees the held force diag(phi_j) (beta d[j] + (1 - beta) (delta_c[j] + c_nom - c_lin)), the period's mean
/// of the lagged damping (beta = tau / Ts (1 - a)). Against the car integrated with the force phi_j d(t)
/// this is within 0.2 % where the lag on the force is 11 % off (damper_prediction_test).
///
/// Input blocking: with `input_blocks` B < N the N moves are B blocks of held moves, the first block one
/// period long and the later ones growing geometrically (block_lengths()), so a horizon that sees the
/// body (0.5 s) costs the solver what the slides' 50 ms horizon did. The condensed variables are then the
/// B block moves U = [u_0; ...; u_{B-1}] (4B).
///
/// Comfort term of period j, over [t_j, t_j + Ts], with z_j = [s_j; v_j; w_j] (s the prediction state):
///   - "integrated" (default): the mean square of the continuous heave acceleration over the period,
///     z_j' M z_j, M of model/sampled_data_cost.hpp (exact, the held inputs, the valve and road included);
///   - "sampled": the acceleration at the start of the period, z_j' h'h z_j.
/// Both use the current input (the feedthrough of technical-notes section 4; through the valve's lag when
/// it has one). The optional road-holding term (dynamic tyre loads) is weighted over the period in the same
/// way. The position terms (roll, heave, pitch, travel) are counted at j = 1..N. See mpc_settings.hpp.
///
/// Everything that depends on neither phi, the state nor the road is computed once in the constructor:
/// phi only scales the input columns (B_j = B2d diag(phi), R, S, r) and, in condensed form, the rows
/// and columns of the Hessian (H = D H0 D + 2 Qu_blocks with D = blockdiag(diag(phi))).
#include <vector>

#include <Eigen/Dense>

#include "semiactive/control/damper_prediction.hpp"
#include "semiactive/control/mpc_settings.hpp"
#include "semiactive/model/damping_bounds.hpp"
#include "semiactive/model/discretisation.hpp"
#include "semiactive/solver/ocp_qp.hpp"

namespace semiactive::control {

/// The road under the four wheels over the horizon: column j is w_j (fl, fr, rl, rr) [m], 4 x N.
using RoadSequence = Eigen::Matrix<double, 4, Eigen::Dynamic>;
/// The dampers' authority over the horizon: column j is phi over period j [m/s], 4 x N.
using SchedulingSequence = Eigen::Matrix<double, 4, Eigen::Dynamic>;

class MpcPredictionModel {
 public:
  using CornerMatrix = Eigen::Matrix<double, 4, 4>;  ///< 4 x 4
  /// The prediction state s: the car's x (14), the valve's force f (4) when it lags (its damping beyond
  /// c_lin under moving_valve()), the W_k filter's state (4) when the comfort term is W_k-weighted.
  using State = Eigen::Ref<const Eigen::VectorXd>;

  /// Validates the settings (std::invalid_argument). Allocates. `damper` is the damper the law predicts
  /// (default: ideal, no lag, the slides' model).
  MpcPredictionModel(const model::FullCarModel& car, const model::DiscreteModel& discrete,
                     const MpcCostSettings& settings, const DamperPrediction& damper = {});

  int horizon() const noexcept { return settings_.horizon; }
  /// Number of distinct moves (input blocks) B; equals horizon() without blocking.
  int blocks() const noexcept { return static_cast<int>(block_lengths_.size()); }
  bool blocked() const noexcept { return blocks() < horizon(); }
  /// Periods of each block (sum = horizon()).
  const std::vector<int>& block_lengths() const noexcept { return block_lengths_; }
  int variables() const noexcept { return 4 * blocks(); }  ///< condensed size, 4 B
  /// Size of the prediction state: the car's 14, then 4 for the valve's force when it lags, then 4 for the
  /// W_k comfort filter with comfort_weighting = "wk".
  int states() const noexcept { return states_; }
  const MpcCostSettings& settings() const noexcept { return settings_; }
  const DamperPrediction& damper() const noexcept { return damper_; }
  const model::DampingBounds& bounds() const noexcept { return bounds_; }
  /// A moving schedule with a lagging valve: the prediction state's valve slot holds the lagged damping
  /// beyond c_lin, and the stage-wise QP's A and Q change with the schedule.
  bool moving_valve() const noexcept { return moving_valve_; }
  const model::FullCarModel& car() const noexcept { return *car_; }
  const model::DiscreteModel& discrete() const noexcept { return discrete_; }
  /// Box of delta_c per corner [N s/m]: c_min - c_nom and c_max - c_nom.
  const model::CornerVector& lower() const noexcept { return lower_; }
  const model::CornerVector& upper() const noexcept { return upper_; }
  /// Qu diagonal (4) [1 / (N s/m)^2], per period.
  const model::CornerVector& input_weight() const noexcept { return qu_; }
  /// The discrete prediction: s+ = Ad s + Bv v + Bw w (states() x states(), x 4, x 4), of the frozen form
  /// (the valve's force in s); under moving_valve() the stage-wise QP's A_j, B_j, b_j from update().
  const Eigen::MatrixXd& state_transition() const noexcept { return ad_; }
  const Eigen::MatrixXd& force_input() const noexcept { return bv_; }
  const Eigen::MatrixXd& road_input() const noexcept { return bw_; }

  /// The weighted period matrix of the comfort and road-holding terms ((states() + 8)^2, on [s; v; w]):
  /// xi1 / a_max^2 M_a + xi6 sum_c M_t,c.
  const Eigen::MatrixXd& acceleration_weight() const noexcept { return m_; }
  /// Roll, heave, pitch and the four travels, weighted (7 x states()).
  const Eigen::MatrixXd& position_rows() const noexcept { return p_; }

  /// The scheduling of x: the authority phi of each corner (damper_prediction.hpp) at its deflection and
  /// its deflection rate, the rate saturated to +/- max_deflection_rate. Returns false (phi = 0) when x
  /// is not finite. No allocation.
  bool scheduling(const model::StateVector& x, model::CornerVector& phi) const noexcept;
  /// The prediction state of x with the damping in force now (the valve's, [N s/m]) and the state of the
  /// W_k comfort filter (comfort_weighting = "wk"), under the scheduling phi; `s` has states() entries.
  /// No allocation.
  void prediction_state(const model::StateVector& x, const model::CornerVector& damping_in_force,
                        const model::CornerVector& comfort_filter, const model::CornerVector& phi,
                        Eigen::Ref<Eigen::VectorXd> s) const noexcept;
  /// The W_k comfort filter at the end of the period that starts at the prediction state s with the move
  /// delta_c and the road w (the filter of the predicted acceleration; unchanged without W_k weighting).
  /// No allocation.
  void advance_comfort_filter(State s, const model::CornerVector& phi, const model::CornerVector& delta_c,
                              const model::CornerVector& w,
                              model::CornerVector& comfort_filter) const noexcept;
  /// The valve over one period: the damping in force at its end from the damping now and the command
  /// [N s/m] (the command itself without lag). No allocation.
  void advance_valve(model::CornerVector& damping_in_force,
                     const model::CornerVector& command) const noexcept;

  /// The schedule along the last plan (4B block moves, shifted by the period since) from the prediction
  /// state s0 with the road sequence: phi_j at the state the plan predicts for period j (scheduling =
  /// "predicted"). `s` and `next` are scratch vectors of states() entries. No allocation.
  void schedule_along_plan(State s0, const Eigen::VectorXd& plan, const RoadSequence& road,
                           SchedulingSequence& phi, Eigen::VectorXd& s, Eigen::VectorXd& next) const noexcept;

  /// A QP of the right sizes with the parts that never change (A, Q, bounds) filled in. Allocates.
  /// It has one move per period: with input blocking it is the unblocked problem, of which the blocked
  /// plan is a feasible, not an optimal, point.
  solver::OcpQp make_qp() const;
  /// Overwrites the step-dependent parts of qp (x0, B, b, S, R, q, r) for the prediction state s. No
  /// allocation. This and the next one are the frozen form (phi held, the valve's force in s): under
  /// moving_valve() the schedule's update() below is the law's QP.
  void update(solver::OcpQp& qp, State s, const RoadSequence& road,
              const model::CornerVector& phi) const noexcept;
  /// The same with the road held at w over the horizon.
  void update(solver::OcpQp& qp, State s, const model::CornerVector& w,
              const model::CornerVector& phi) const noexcept;
  /// The same with the authority of each period (4 x N). No allocation.
  void update(solver::OcpQp& qp, State s, const RoadSequence& road,
              const SchedulingSequence& phi) const noexcept;

  /// Condensed form of the same QP in the block moves U (4B): J(U) = 1/2 U'HU + g'U + const.
  /// H (4B x 4B) and g (4B) must be sized already; road is 4 x N. No allocation. The frozen form, as the
  /// update() with one phi (under moving_valve() the schedule's condense() below is the law's QP).
  void condense(State s, const RoadSequence& road, const model::CornerVector& phi, Eigen::MatrixXd& H,
                Eigen::VectorXd& g) const noexcept;
  /// The same with the road held at w over the horizon.
  void condense(State s, const model::CornerVector& w, const model::CornerVector& phi, Eigen::MatrixXd& H,
                Eigen::VectorXd& g) const noexcept;
  /// Buffers of the condensed form under a schedule that moves over the horizon.
  struct CondenseWorkspace {
    Eigen::MatrixXd t;                  // H0p Dp K: 4N x 4B
    Eigen::VectorXd gradient;           // per period: 4N
    Eigen::MatrixXd road_change;        // the road's change from its value now: N x 4
    Eigen::MatrixXd tail, tail_end;     // the valve's geometric sums of H0p's columns: 4N x 4 (or empty)
    Eigen::MatrixXd t_rows;             // T': 4B x 4N
    Eigen::MatrixXd row_tail, row_end;  // the same of T's rows: 4B x 4
  };
  CondenseWorkspace make_condense_workspace() const;
  /// The condensed QP under the schedule phi (4 x N): frozen scheduling reads its first column only. No
  /// allocation.
  void condense(State s, const RoadSequence& road, const SchedulingSequence& phi, Eigen::MatrixXd& H,
                Eigen::VectorXd& g, CondenseWorkspace& work) const noexcept;
  /// The phi-free condensed parts (for tests): H0 (4B x 4B) for the forces v = D U, Fx (4B x states()),
  /// Fw (4B x 4N) on the stacked road sequence.
  const Eigen::MatrixXd& condensed_force_hessian() const noexcept { return h0_; }
  const Eigen::MatrixXd& condensed_state_gradient() const noexcept { return fx_; }
  const Eigen::MatrixXd& condensed_road_gradient() const noexcept { return fw_; }

 private:
  void build_prediction(const model::FullCarModel& linear_car, const model::DiscreteModel& discrete);
  void build_condensed();
  /// The discrete car over a period (s+ = ad s + bv v + bw w) and its weighted period matrix on [s; v; w],
  /// with the valve's force states (lag) or without them.
  void period_model(const model::FullCarModel& car, const model::DiscreteModel& discrete, bool lag,
                    Eigen::MatrixXd& ad, Eigen::MatrixXd& bv, Eigen::MatrixXd& bw, Eigen::MatrixXd& m) const;
  void condense_over(const std::vector<int>& lengths, const Eigen::MatrixXd& ad, const Eigen::MatrixXd& bv,
                     const Eigen::MatrixXd& bw, const Eigen::MatrixXd& m, Eigen::MatrixXd& h0,
                     Eigen::MatrixXd& fx, Eigen::MatrixXd& fw) const;
  /// The stage-wise QP under a moving schedule with the valve's lag on the damping.
  void update_moving_valve(solver::OcpQp& qp, const RoadSequence& road,
                           const SchedulingSequence& phi) const noexcept;
  /// The held force of a period beyond the linear part, from the lagged damping d beyond c_lin at its
  /// start and the move: phi (beta d + (1 - beta) (delta_c + c_nom - c_lin)).
  model::CornerVector held_force(const model::CornerVector& phi, const model::CornerVector& damping,
                                 const model::CornerVector& delta_c) const noexcept;
  void finish_condensed_hessian(const model::CornerVector& phi, Eigen::MatrixXd& H) const noexcept;
  void finish_condensed_gradient(const model::CornerVector& phi, Eigen::VectorXd& g) const noexcept;
  /// The held force beyond the linear part at delta_c = 0: diag(phi) (c_nom - c_lin).
  model::CornerVector nominal_force(const model::CornerVector& phi) const noexcept {
    return phi.cwiseProduct(nominal_offset_);
  }

  const model::FullCarModel* car_;
  model::DiscreteModel discrete_;
  MpcCostSettings settings_;
  DamperPrediction damper_;
  model::DampingBounds bounds_;
  int states_ = model::kStates;
  int force_state_ = model::kStates, filter_state_ = model::kStates;  // first index of f and of the filter
  double valve_decay_ = 0.0;                                          // a = exp(-Ts / tau)
  bool moving_valve_ = false;  // predicted scheduling with a lagging valve: the state holds its damping
  double valve_mean_ = 0.0;    // beta = tau / Ts (1 - a): the period's mean of a unit decay (moving_valve_)
  double er_gain_ = 1.0;       // the ER law's gain at its reference rate (its authority's divisor)
  std::vector<int> block_lengths_;
  model::CornerVector lower_, upper_, qu_;
  model::CornerVector linear_damping_, nominal_offset_;  // c_lin; c_nom - c_lin
  bool has_nominal_force_ = false;                       // c_nom != c_lin: the origin holds a force
  Eigen::MatrixXd ad_, bv_, bw_;                         // discrete prediction
  Eigen::MatrixXd m_;                                    // (states + 8)^2 weighted comfort matrix
  Eigen::MatrixXd mxx_, mvx_, mxw_;                      // states^2, 4 x states, states x 4
  CornerMatrix mvv_, mvw_;
  Eigen::MatrixXd p_;                                  // 7 x states
  Eigen::MatrixXd position_hessian_;                   // 2 p' p: states x states
  Eigen::MatrixXd h0_, fx_, fw_, fw_held_, h0_held_;   // condensed, phi-free; *_held_: summed blocks
  Eigen::MatrixXd h0_period_, fx_period_, fw_period_;  // the same per period (predicted scheduling)
  Eigen::MatrixXd fw_period_held_;                     // fw_period_ on a road held over the horizon: 4N x 4
  // moving_valve_: the car without the valve's states in the same layout (zero at the valve's slot).
  Eigen::MatrixXd ad_m_, bv_m_, bw_m_, m_m_, mxx_m_, mvx_m_, mxw_m_;
  CornerMatrix mvv_m_, mvw_m_;
};

/// Lengths of B blocks covering N periods: the first one period long, the others growing geometrically
/// (each at least one period). B >= N gives N blocks of one period.
std::vector<int> input_block_lengths(int horizon, int blocks);

}  // namespace semiactive::control
