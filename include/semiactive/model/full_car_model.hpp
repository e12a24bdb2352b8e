#pragma once
/// The 7-DOF vertical full-car model (heave, roll, pitch, four wheels), linear about static equilibrium.
///
/// Coordinates q = [z_s, theta, phi, z_us_fl, z_us_fr, z_us_rl, z_us_rr] (m, rad), state x = [q; q_dot].
/// theta is roll, phi is pitch. Corner heights of the body: z_s_c = T (z_s, theta, phi) with
///   T = [1  tf -lf; 1 -tf -lf; 1  tr  lr; 1 -tr  lr]   (rows fl, fr, rl, rr).
/// Suspension deflection z_def = T q_b - z_us = E q, suspension force on the body F_s = k z_def + F_d
/// (pulls the body down when the suspension is extended), tyre force F_t = kt (z_us - z_r).
/// The generalised forces follow from the kinematics by virtual work: body -T' F_s, wheels +F_s - F_t.
/// (The source slides' roll and pitch equations carry the opposite sign; see docs/technical-notes.)
///
///   x_dot = A x + B1 w + B2 u,   w = road heights (4, m),  u = damper force beyond c_nom z_def_dot (4, N).
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Dense>

#include "semiactive/model/vehicle_parameters.hpp"

namespace semiactive::model {

inline constexpr int kPositions = 7;
inline constexpr int kStates = 14;
inline constexpr int kRoadInputs = 4;
inline constexpr int kDamperInputs = 4;
inline constexpr int kMeasurements = 8;

using PositionMatrix = Eigen::Matrix<double, kPositions, kPositions>;  ///< 7 x 7
using StateVector = Eigen::Matrix<double, kStates, 1>;                 ///< 14
using StateMatrix = Eigen::Matrix<double, kStates, kStates>;           ///< 14 x 14
using InputMatrix = Eigen::Matrix<double, kStates, 4>;                 ///< 14 x 4
using CornerVector = Eigen::Matrix<double, 4, 1>;                      ///< fl, fr, rl, rr
using CornerMap = Eigen::Matrix<double, 4, 3>;                         ///< (z_s, theta, phi) -> corners
using DeflectionMap = Eigen::Matrix<double, 4, kPositions>;            ///< q -> per-corner quantity
using MeasurementVector = Eigen::Matrix<double, kMeasurements, 1>;     ///< 8

/// Index of each state in x.
namespace state {
inline constexpr int heave = 0, roll = 1, pitch = 2, wheel_fl = 3;  ///< wheel c at wheel_fl + c
inline constexpr int velocity = 7;                                  ///< q_dot_i at velocity + i
}  // namespace state

/// What the car measures: the slides' (4 corner body accelerations + 4 unsprung displacements) or a
/// production car's (4 corner body accelerations + 4 suspension deflections from height sensors).
enum class MeasurementSet { slides, production };
std::string_view to_string(MeasurementSet set);
/// Throws std::invalid_argument for a name other than "slides" or "production".
MeasurementSet parse_measurement_set(std::string_view name);

/// y = C x + D1 w + D2 u for the 8 measurements of a set.
struct MeasurementMap {
  MeasurementSet set = MeasurementSet::slides;
  std::vector<std::string> names;                          ///< 8
  Eigen::Matrix<double, kMeasurements, kStates> C;         ///< 8 x 14
  Eigen::Matrix<double, kMeasurements, kRoadInputs> D1;    ///< 8 x 4
  Eigen::Matrix<double, kMeasurements, kDamperInputs> D2;  ///< 8 x 4
};

/// Named performance outputs z = C x + D1 w + D2 u (rows in the order of `names`).
struct OutputMap {
  std::vector<std::string> names;
  Eigen::MatrixXd C, D1, D2;
  /// Row of a named output; throws std::out_of_range for an unknown name.
  int row(std::string_view name) const;
};

class FullCarModel {
 public:
  /// Validates the parameters (std::invalid_argument on a non-physical value).
  explicit FullCarModel(VehicleParameters parameters);

  const VehicleParameters& parameters() const { return parameters_; }

  const PositionMatrix& mass_matrix() const { return mass_; }              ///< M [kg, kg m^2]
  const PositionMatrix& stiffness_matrix() const { return stiffness_; }    ///< K [N/m ...]
  const PositionMatrix& damping_matrix() const { return damping_; }        ///< C, nominal damping
  const CornerMap& corner_map() const { return corner_map_; }              ///< T
  const DeflectionMap& deflection_map() const { return deflection_map_; }  ///< E, z_def = E q

  /// Continuous state matrix with the nominal damping in it.
  const StateMatrix& A() const { return a_; }
  /// Continuous state matrix without any damping: x_dot = A0 x + B1 w + B2 F_d for a total damper force.
  const StateMatrix& undamped_A() const { return a_undamped_; }
  const InputMatrix& B1() const { return b1_; }  ///< road heights -> state derivative
  const InputMatrix& B2() const { return b2_; }  ///< damper forces -> state derivative

  MeasurementMap measurements(MeasurementSet set) const;
  /// heave_acceleration, roll, pitch, heave, then per corner c in fl, fr, rl, rr:
  /// deflection_c, deflection_rate_c, tyre_deflection_c (z_us - z_r), dynamic_tyre_load_c (kt (z_r - z_us),
  /// positive when the tyre presses harder on the ground), body_acceleration_c.
  OutputMap performance_outputs() const;

  CornerVector deflection(const StateVector& x) const { return deflection_map_ * x.head<kPositions>(); }
  CornerVector deflection_rate(const StateVector& x) const { return deflection_map_ * x.tail<kPositions>(); }

  static std::vector<std::string> state_names();
  static std::vector<std::string> road_names();
  static std::vector<std::string> input_names();

 private:
  VehicleParameters parameters_;
  PositionMatrix mass_, stiffness_, damping_;
  CornerMap corner_map_;
  DeflectionMap deflection_map_;
  StateMatrix a_, a_undamped_;
  InputMatrix b1_, b2_;
};

}  // namespace semiactive::model
