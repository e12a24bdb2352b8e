#pragma once
/// The plant of the clairvoyant limit: the simulator's car (plant::FullCarPlant: RK4 at its plant step, the
/// damper's force law and lag, tyre contact and bump stops) over one control period, as a map of the period
/// state X_k = [x_k; s_k] and the command u_k, differentiable in both:
///
///   X_{k+1} = Phi_k(X_k, u_k),   x: the 14 states, s: the damper's own state (4: the damping in force of the
///   ideal damper [N s/m], the duty cycle of the ER damper [-]), u: the damping command [N s/m].
///
/// Each of the period's n = Ts / h RK4 steps holds s (the plant's damper advances after the step):
/// s <- s + b (sigma(u) - s), b = 1 - exp(-h / tau), sigma the command's target (the damping itself, or the
/// ER damper's duty cycle for it); tau = 0: s = sigma(u) from the start of the period. The samples the
/// metrics read are taken for every RK4 step as the simulator's log has them: the heave acceleration's two
/// one-sided values, at the step's start and at its end, both with the damper state that acted over the step
/// (the command's jump and the valve's move fall between steps), and the four dynamic tyre loads at its end.
/// The derivative is the RK4 step's own (the stage points included), by the chain rule through its four
/// stages, so it is exact for the discrete plant; where the plant is not smooth (a tyre leaving the road, a
/// bump stop's edge, the ER damper's projection onto the dissipative set) it is the derivative of the branch
/// the trajectory is on.
#include <vector>

#include <Eigen/Core>

#include "semiactive/damper/er_damper.hpp"
#include "semiactive/model/damping_bounds.hpp"
#include "semiactive/model/full_car_model.hpp"
#include "semiactive/plant/bump_stop.hpp"
#include "semiactive/plant/full_car_plant.hpp"
#include "semiactive/plant/tyre_contact.hpp"
#include "semiactive/road/wheel_road.hpp"

namespace semiactive::limit {

inline constexpr int kPeriodStates = model::kStates + model::kCorners;  ///< 18: x and the damper state s
inline constexpr int kCommands = model::kCorners;                       ///< 4
/// Heave acceleration at the step's start and end, 4 dynamic tyre loads at its end.
inline constexpr int kSampleValues = 2 + model::kCorners;
inline constexpr int kPeriodVariables = kPeriodStates + kCommands;  ///< 22: [X; u]

using PeriodState = Eigen::Matrix<double, kPeriodStates, 1>;
using PeriodStateMatrix = Eigen::Matrix<double, kPeriodStates, kPeriodStates>;  ///< 18 x 18
using PeriodInputMatrix = Eigen::Matrix<double, kPeriodStates, kCommands>;      ///< 18 x 4
/// One row per RK4 step of the period: [heave acceleration at its start, at its end (m/s^2), dynamic tyre
/// load fl..rr (N)]. Row-major: the period's samples are one vector, value i of step j at 6 j + i.
using PeriodSamples = Eigen::Matrix<double, Eigen::Dynamic, kSampleValues, Eigen::RowMajor>;  ///< n x 6
/// d(samples)/d[X; u]: row 6 j + i is value i of step j.
using SampleJacobian = Eigen::Matrix<double, Eigen::Dynamic, kPeriodVariables, Eigen::RowMajor>;  ///< 6n x 22

enum class LimitDamper { ideal, er };

/// The damper of the plant as the limit sees it.
struct LimitDamperSettings {
  LimitDamper kind = LimitDamper::ideal;
  model::DampingBounds bounds;
  double time_constant = 0.0;  ///< tau [s] of the valve (ideal) or of the duty cycle (ER)
  damper::ErDamperSettings er;
};

/// The derivatives of one period.
struct PeriodJacobian {
  PeriodStateMatrix A;     ///< dX_{k+1} / dX_k
  PeriodInputMatrix B;     ///< dX_{k+1} / du_k
  SampleJacobian samples;  ///< d(samples) / d[X_k; u_k]
};

class LimitPlant {
 public:
  /// Keeps references to car and road (both must outlive it). `ts` is the control period, a whole number of
  /// plant steps. Throws std::invalid_argument otherwise.
  LimitPlant(const model::FullCarModel& car, const road::WheelRoad& road, const plant::PlantSettings& plant,
             const LimitDamperSettings& damper, double ts);

  int steps_per_period() const { return steps_; }
  double ts() const { return ts_; }
  double step() const { return h_; }
  const model::DampingBounds& bounds() const { return damper_.bounds; }
  /// The static load of each tyre [N] (the reference of the tyre-load ratio).
  const model::CornerVector& static_load() const { return static_load_; }
  /// X_0 at t = 0: the car at rest in its static equilibrium over the road, the damper at nominal damping
  /// (as plant::FullCarPlant::reset(0)).
  PeriodState initial_state() const;
  /// One period from X at time `t` [s] with the command u held: writes X_{k+1} and the samples of its steps
  /// (resized to n x 6), and the derivatives when `jacobian` is not null. `t` is advanced by n steps of h (as
  /// the plant's clock is, so that the road is read at the same times).
  void period(double& t, const PeriodState& X, const model::CornerVector& u, PeriodState& next,
              PeriodSamples& samples, PeriodJacobian* jacobian = nullptr) const;

 private:
  using Jacobian14 = Eigen::Matrix<double, model::kStates, model::kStates>;
  using JacobianS = Eigen::Matrix<double, model::kStates, model::kCorners>;
  /// x_dot at (t, x) with the damper state s and road heights w; Fx, Fs its derivatives when not null.
  model::StateVector rate(const model::CornerVector& w, const model::StateVector& x,
                          const model::CornerVector& s, Jacobian14* Fx, JacobianS* Fs) const;
  /// The damper force of each corner and its derivatives in deflection, rate and state.
  void damper_force(const model::CornerVector& z, const model::CornerVector& v, const model::CornerVector& s,
                    model::CornerVector& F, model::CornerVector& dz, model::CornerVector& dv,
                    model::CornerVector& ds) const;
  /// The damper state the command asks for (sigma(u)) and its slope.
  void target(const model::CornerVector& u, model::CornerVector& sigma, model::CornerVector& slope) const;
  model::CornerVector road(double t) const;

  const model::FullCarModel* car_;
  const road::WheelRoad* road_;
  LimitDamperSettings damper_;
  double ts_, h_, blend_;
  int steps_;
  std::array<plant::TyreContact, model::kCorners> tyres_;
  plant::BumpStop stop_;
  model::CornerVector unsprung_mass_, static_load_;
  Eigen::Matrix<double, model::kCorners, model::kStates> deflection_, deflection_rate_;  ///< 4 x 14
};

}  // namespace semiactive::limit
