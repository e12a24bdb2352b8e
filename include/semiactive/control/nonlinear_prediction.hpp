#pragma once
/// The prediction of the nonlinear MPC (control/nonlinear_mpc.hpp): the car with the damper it has, one
/// control period at a time, and the period's derivatives, for a real-time iteration (Gauss-Newton along the
/// planned trajectory).
///
/// Period state X = [x; s]: the car's 14 states and the valve's state s of each corner (the damping in force
/// [N s/m] for the linear force law, the ER damper's duty cycle [-] for its law). Over one period the
/// command u (damping [N s/m]) asks for sigma(u) (u itself, or the duty cycle whose equivalent damping at
/// the reference rate is u, clamped into [0, 1]); the valve follows through its first-order lag,
/// s(t) = sigma + (s_k - sigma) exp(-t / tau). The car is integrated by `substeps` RK4 steps per period with
/// the valve state held at its mean over each step; the road height is interpolated linearly between the
/// period's two ends. The force law is the one of control/damper_prediction.hpp, projected onto the
/// dissipative set for the ER damper (a damper cannot push), without tyre lift-off or bump stops.
///
/// The derivatives are the integrator's own (chain rule through the RK4 stages), exact for the discrete map:
/// the Gauss-Newton model of the LQ problem the MPC solves each period. Fixed sizes: nothing is allocated.
#include <Eigen/Core>

#include "semiactive/control/damper_prediction.hpp"
#include "semiactive/model/damping_bounds.hpp"
#include "semiactive/model/full_car_model.hpp"

namespace semiactive::control {

inline constexpr int kPredictionStates = model::kStates + model::kCorners;  ///< 18: x and the valve state s
/// Residuals of a period's end: heave acceleration [m/s^2] and the four dynamic tyre loads [N].
inline constexpr int kPeriodResiduals = 1 + model::kCorners;

using PredictionState = Eigen::Matrix<double, kPredictionStates, 1>;
using PredictionStateMatrix = Eigen::Matrix<double, kPredictionStates, kPredictionStates>;
using PredictionInputMatrix = Eigen::Matrix<double, kPredictionStates, model::kCorners>;
using PeriodResiduals = Eigen::Matrix<double, kPeriodResiduals, 1>;
/// d(residuals at the period's end) / d[X_k; u_k].
using PeriodResidualJacobian = Eigen::Matrix<double, kPeriodResiduals, kPredictionStates + model::kCorners>;

struct PeriodDerivatives {
  PredictionStateMatrix A;        ///< dX_{k+1} / dX_k
  PredictionInputMatrix B;        ///< dX_{k+1} / du_k
  PeriodResidualJacobian output;  ///< d(residuals) / d[X_k; u_k]
};

class NonlinearPrediction {
 public:
  /// `car` must outlive the prediction. Throws std::invalid_argument for ts <= 0, substeps outside [1, 20],
  /// a non-finite or negative time constant, or c_max <= c_min.
  NonlinearPrediction(const model::FullCarModel& car, const model::DampingBounds& bounds,
                      const DamperPrediction& damper, double ts, int substeps);

  /// X_{k+1} from X_k with the command u held and the road going from w0 to w1 over the period; the
  /// residuals at its end; the derivatives when `derivatives` is not null.
  void period(const PredictionState& X, const model::CornerVector& u, const model::CornerVector& w0,
              const model::CornerVector& w1, PredictionState& next, PeriodResiduals& residuals,
              PeriodDerivatives* derivatives = nullptr) const noexcept;

  /// The valve state the command asks for (sigma(u)).
  model::CornerVector valve_target(const model::CornerVector& u) const noexcept;
  /// The valve state after one period of command u from s (the law's own valve model).
  model::CornerVector advance_valve(const model::CornerVector& s,
                                    const model::CornerVector& u) const noexcept;

  const model::FullCarModel& car() const noexcept { return *car_; }
  const model::DampingBounds& bounds() const noexcept { return bounds_; }
  const DamperPrediction& damper() const noexcept { return damper_; }
  double ts() const noexcept { return ts_; }
  /// The static load of each tyre [N].
  const model::CornerVector& static_load() const noexcept { return static_load_; }

 private:
  /// The derivatives of the accelerations (x_dot's lower half: the upper half is the velocities, d/dx =
  /// [0 I], d/ds = 0) in x and s.
  using CarJacobian = Eigen::Matrix<double, model::kPositions, model::kStates>;
  using ValveJacobian = Eigen::Matrix<double, model::kPositions, model::kCorners>;
  /// x_dot with the valve state s and road w; the accelerations' derivatives in x and s when `fx` is not
  /// null.
  model::StateVector rate(const model::CornerVector& w, const model::StateVector& x,
                          const model::CornerVector& s, CarJacobian* fx, ValveJacobian* fs) const noexcept;
  void target(const model::CornerVector& u, model::CornerVector& sigma,
              model::CornerVector& slope) const noexcept;

  const model::FullCarModel* car_;
  model::DampingBounds bounds_;
  DamperPrediction damper_;
  double ts_, h_;
  int substeps_;
  double decay_ = 0.0;         ///< exp(-h / tau) of one substep (0 without lag)
  double period_decay_ = 0.0;  ///< exp(-Ts / tau) of one control period (0 without lag)
  double mean_weight_ = 0;     ///< the weight of s_k in the valve state's mean over a substep
  model::CornerVector static_load_, tyre_stiffness_;
  Eigen::Matrix<double, model::kCorners, model::kStates> deflection_, deflection_rate_;  ///< 4 x 14
};

}  // namespace semiactive::control
