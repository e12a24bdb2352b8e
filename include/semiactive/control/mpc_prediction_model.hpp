#pragma once
/// The LPV prediction model and the cost of the MPC laws (docs/mpc.md).
///
/// At step k the scheduling rho = z_def_dot (4, m/s) is read from the state estimate and frozen over the
/// horizon; the inputs are delta_c (4, N s/m, damping beyond nominal per corner), the damper forces
/// beyond nominal v = diag(rho) delta_c, and the road w_j (4, m) under the wheels over period j is a given
/// sequence (held at the current estimate without preview):
///
///   x[j+1] = Ad x[j] + B1d w_j + B2d diag(rho) delta_c[j],   j = 0..N-1,
///   c_min - c_nom <= delta_c[j] <= c_max - c_nom.
///
/// Input blocking: with `input_blocks` B < N the N moves are B blocks of held moves, the first block one
/// period long and the later ones growing geometrically (block_lengths()), so a horizon that sees the
/// body (0.5 s) costs the solver what the slides' 50 ms horizon did. The condensed variables are then the
/// B block moves U = [u_0; ...; u_{B-1}] (4B).
///
/// Comfort term of period j, over [t_j, t_j + Ts], with z_j = [x_j; v_j; w_j] (22):
///   - "integrated" (default): the mean square of the continuous heave acceleration over the period,
///     z_j' M z_j, M of model/sampled_data_cost.hpp (exact, the held force and road included);
///   - "sampled": the acceleration at the start of the period with the new force, z_j' h'h z_j.
/// Both use the current input (the feedthrough of technical-notes section 4). The optional road-holding
/// term (dynamic tyre loads) is weighted over the period in the same way. The position terms (roll,
/// heave, pitch, travel) are counted at j = 1..N. See mpc_settings.hpp for the weights.
///
/// Everything that depends on neither rho, the state nor the road is computed once in the constructor:
/// rho only scales the input columns (B_j = B2d diag(rho), R, S, r) and, in condensed form, the rows
/// and columns of the Hessian (H = D H0 D + 2 Qu_blocks with D = blockdiag(diag(rho))).
#include <vector>

#include <Eigen/Dense>

#include "semiactive/control/mpc_settings.hpp"
#include "semiactive/model/damping_bounds.hpp"
#include "semiactive/model/discretisation.hpp"
#include "semiactive/solver/ocp_qp.hpp"

namespace semiactive::control {

/// The road under the four wheels over the horizon: column j is w_j (fl, fr, rl, rr) [m], 4 x N.
using RoadSequence = Eigen::Matrix<double, 4, Eigen::Dynamic>;

class MpcPredictionModel {
 public:
  using StateMatrix = model::StateMatrix;                              ///< 14 x 14
  using CornerMatrix = Eigen::Matrix<double, 4, 4>;                    ///< 4 x 4
  using InputStateMatrix = Eigen::Matrix<double, 4, model::kStates>;   ///< 4 x 14
  using StateCornerMatrix = Eigen::Matrix<double, model::kStates, 4>;  ///< 14 x 4
  using PositionRows = Eigen::Matrix<double, 7, model::kStates>;       ///< 7 x 14

  /// Validates the settings (std::invalid_argument). Allocates.
  MpcPredictionModel(const model::FullCarModel& car, const model::DiscreteModel& discrete,
                     const MpcCostSettings& settings);

  int horizon() const noexcept { return settings_.horizon; }
  /// Number of distinct moves (input blocks) B; equals horizon() without blocking.
  int blocks() const noexcept { return static_cast<int>(block_lengths_.size()); }
  bool blocked() const noexcept { return blocks() < horizon(); }
  /// Periods of each block (sum = horizon()).
  const std::vector<int>& block_lengths() const noexcept { return block_lengths_; }
  int variables() const noexcept { return 4 * blocks(); }  ///< condensed size, 4 B
  const MpcCostSettings& settings() const noexcept { return settings_; }
  const model::DampingBounds& bounds() const noexcept { return bounds_; }
  const model::FullCarModel& car() const noexcept { return *car_; }
  const model::DiscreteModel& discrete() const noexcept { return discrete_; }
  /// Box of delta_c per corner [N s/m]: c_min - c_nom and c_max - c_nom.
  const model::CornerVector& lower() const noexcept { return lower_; }
  const model::CornerVector& upper() const noexcept { return upper_; }
  /// Qu diagonal (4) [1 / (N s/m)^2], per period.
  const model::CornerVector& input_weight() const noexcept { return qu_; }

  /// The weighted period matrix of the comfort and road-holding terms (22 x 22, on [x; v; w]):
  /// xi1 / a_max^2 M_a + xi6 sum_c M_t,c.
  const Eigen::MatrixXd& acceleration_weight() const noexcept { return m_; }
  const PositionRows& position_rows() const noexcept { return p_; }

  /// rho = z_def_dot of x, each saturated to +/- max_deflection_rate. Returns false (rho = 0) when x is
  /// not finite. No allocation.
  bool scheduling(const model::StateVector& x, model::CornerVector& rho) const noexcept;

  /// A QP of the right sizes with the parts that never change (A, Q, bounds) filled in. Allocates.
  /// It has one move per period: with input blocking it is the unblocked problem, of which the blocked
  /// plan is a feasible, not an optimal, point.
  solver::OcpQp make_qp() const;
  /// Overwrites the step-dependent parts of qp (x0, B, b, S, R, q, r). No allocation.
  void update(solver::OcpQp& qp, const model::StateVector& x, const RoadSequence& road,
              const model::CornerVector& rho) const noexcept;
  /// The same with the road held at w over the horizon.
  void update(solver::OcpQp& qp, const model::StateVector& x, const model::CornerVector& w,
              const model::CornerVector& rho) const noexcept;

  /// Condensed form of the same QP in the block moves U (4B): J(U) = 1/2 U'HU + g'U + const.
  /// H (4B x 4B) and g (4B) must be sized already; road is 4 x N. No allocation.
  void condense(const model::StateVector& x, const RoadSequence& road, const model::CornerVector& rho,
                Eigen::MatrixXd& H, Eigen::VectorXd& g) const noexcept;
  /// The same with the road held at w over the horizon.
  void condense(const model::StateVector& x, const model::CornerVector& w, const model::CornerVector& rho,
                Eigen::MatrixXd& H, Eigen::VectorXd& g) const noexcept;
  /// The rho-free condensed parts (for tests): H0 (4B x 4B) for the forces v = D U, Fx (4B x 14),
  /// Fw (4B x 4N) on the stacked road sequence.
  const Eigen::MatrixXd& condensed_force_hessian() const noexcept { return h0_; }
  const Eigen::MatrixXd& condensed_state_gradient() const noexcept { return fx_; }
  const Eigen::MatrixXd& condensed_road_gradient() const noexcept { return fw_; }

 private:
  void finish_condensed_hessian(const model::CornerVector& rho, Eigen::MatrixXd& H) const noexcept;
  const model::FullCarModel* car_;
  model::DiscreteModel discrete_;
  MpcCostSettings settings_;
  model::DampingBounds bounds_;
  std::vector<int> block_lengths_;
  model::CornerVector lower_, upper_, qu_;
  Eigen::MatrixXd m_;  // 22 x 22 weighted comfort matrix
  StateMatrix mxx_;
  InputStateMatrix mvx_;
  StateCornerMatrix mxw_;
  CornerMatrix mvv_, mvw_;
  PositionRows p_;
  Eigen::MatrixXd h0_, fx_, fw_, fw_held_;  // condensed, rho-free; fw_held_ = Fw summed over the periods
};

/// Lengths of B blocks covering N periods: the first one period long, the others growing geometrically
/// (each at least one period). B >= N gives N blocks of one period.
std::vector<int> input_block_lengths(int horizon, int blocks);

}  // namespace semiactive::control
