#pragma once
/// The LPV prediction model and the cost of the MPC laws (issue 5, points 1-3; docs/mpc.md).
///
/// At step k the scheduling rho = z_def_dot (4, m/s) is read from the state estimate and frozen over the
/// horizon; the inputs are delta_c (4, N s/m, damping beyond nominal per corner) and the road w (4, m)
/// is held at its current estimate:
///
///   x[j+1] = Ad x[j] + B1d w + B2d diag(rho) delta_c[j],   j = 0..N-1,
///   c_min - c_nom <= delta_c[j] <= c_max - c_nom.
///
/// The stage cost of OcpQp stage j (0..N-1) counts the heave acceleration over j -> j+1, which uses the
/// input u_j: a_{j+1} = Ca x_j + Da diag(rho) u_j + D1a w (Ca, Da, D1a: heave_acceleration row of
/// FullCarModel::performance_outputs()). This is the feedthrough of technical-notes section 4; it puts a
/// cross term S_j = 2 wa (Da diag(rho))' Ca in the QP. The position terms (roll, heave, pitch, travel)
/// are counted at j = 1..N. See mpc_settings.hpp for the weights.
///
/// Everything that depends on neither rho, the state nor the road is computed once in the constructor:
/// rho only scales the input columns (B_j = B2d diag(rho), R, S, r) and, in condensed form, the rows
/// and columns of the Hessian (H = D H0 D + 2 Qu with D = blockdiag(diag(rho))).
#include <Eigen/Dense>

#include "semiactive/control/damping_bounds.hpp"
#include "semiactive/control/mpc_settings.hpp"
#include "semiactive/model/discretisation.hpp"
#include "semiactive/solver/ocp_qp.hpp"

namespace semiactive::control {

class MpcPredictionModel {
 public:
  using RowState = Eigen::Matrix<double, 1, model::kStates>;          ///< 1 x 14
  using RowCorner = Eigen::Matrix<double, 1, 4>;                      ///< 1 x 4
  using PositionRows = Eigen::Matrix<double, 7, model::kStates>;      ///< 7 x 14
  using CornerMatrix = Eigen::Matrix<double, 4, 4>;                   ///< 4 x 4
  using InputStateMatrix = Eigen::Matrix<double, 4, model::kStates>;  ///< 4 x 14

  /// Validates the settings (std::invalid_argument). Allocates.
  MpcPredictionModel(const model::FullCarModel& car, const model::DiscreteModel& discrete,
                     const MpcCostSettings& settings);

  int horizon() const noexcept { return settings_.horizon; }
  int variables() const noexcept { return 4 * settings_.horizon; }  ///< condensed size, 4 N
  const MpcCostSettings& settings() const noexcept { return settings_; }
  const DampingBounds& bounds() const noexcept { return bounds_; }
  const model::FullCarModel& car() const noexcept { return *car_; }
  const model::DiscreteModel& discrete() const noexcept { return discrete_; }
  /// Box of delta_c per corner [N s/m]: c_min - c_nom and c_max - c_nom.
  const model::CornerVector& lower() const noexcept { return lower_; }
  const model::CornerVector& upper() const noexcept { return upper_; }
  /// Qu diagonal (4) [1 / (N s/m)^2].
  const model::CornerVector& input_weight() const noexcept { return qu_; }

  /// Weighted output rows of one stage: sqrt(wa) Ca, sqrt(wa) Da (per newton of damper force beyond
  /// nominal), sqrt(wa) D1a; and the weighted position rows (roll, heave, pitch, 4 deflections).
  const RowState& acceleration_state_row() const noexcept { return ca_; }
  const RowCorner& acceleration_force_row() const noexcept { return da_; }
  const RowCorner& acceleration_road_row() const noexcept { return dwa_; }
  const PositionRows& position_rows() const noexcept { return p_; }

  /// rho = z_def_dot of x, each saturated to +/- max_deflection_rate. Returns false (rho = 0) when x is
  /// not finite. No allocation.
  bool scheduling(const model::StateVector& x, model::CornerVector& rho) const noexcept;

  /// A QP of the right sizes with the parts that never change (A, Q, bounds) filled in. Allocates.
  solver::OcpQp make_qp() const;
  /// Overwrites the step-dependent parts of qp (x0, B, b, S, R, q, r). No allocation.
  void update(solver::OcpQp& qp, const model::StateVector& x, const model::CornerVector& w,
              const model::CornerVector& rho) const noexcept;

  /// Condensed form of the same QP in U = [u_0; ...; u_{N-1}] (4N): J(U) = 1/2 U'HU + g'U + const.
  /// H (4N x 4N) and g (4N) must be sized already; no allocation.
  void condense(const model::StateVector& x, const model::CornerVector& w, const model::CornerVector& rho,
                Eigen::MatrixXd& H, Eigen::VectorXd& g) const noexcept;
  /// The rho-free condensed parts (for tests): H0 (4N x 4N) for forces v = D U, Fx (4N x 14), Fw (4N x 4).
  const Eigen::MatrixXd& condensed_force_hessian() const noexcept { return h0_; }
  const Eigen::MatrixXd& condensed_state_gradient() const noexcept { return fx_; }
  const Eigen::MatrixXd& condensed_road_gradient() const noexcept { return fw_; }

 private:
  const model::FullCarModel* car_;
  model::DiscreteModel discrete_;
  MpcCostSettings settings_;
  DampingBounds bounds_;
  model::CornerVector lower_, upper_, qu_;
  RowState ca_;
  RowCorner da_, dwa_;
  PositionRows p_;
  Eigen::MatrixXd h0_, fx_, fw_;  // condensed, rho-free
};

}  // namespace semiactive::control
