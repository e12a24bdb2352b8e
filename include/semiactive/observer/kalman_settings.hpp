#pragma once
/// Settings of the time-varying (LPV) Kalman filter of the augmented model (kalman_observer.hpp).
///
/// Noise model, per control step Ts:
///   road      w[k+1] = lambda w[k] + n_w,   n_w ~ N(0, road_noise^2 I)   (the road's change, m)
///   car       x[k+1] = A(c) x[k] + B_obs n_F + n_x: n_F ~ N(0, force_noise^2 I) the error of the damper
///             force law F = c z_def_dot (N, held over the step, one per corner), n_x each state's
///             remaining model error with standard deviation state_noise x its typical magnitude
///             (default_state_scale())
///   sensors   standard deviations noise_accel (m/s^2) and noise_position (m), as in DesignSettings.
#include <optional>

#include "semiactive/model/er_damper_law.hpp"
#include "semiactive/observer/augmented_model.hpp"
#include "semiactive/observer/design_settings.hpp"

namespace semiactive::observer {

struct KalmanSettings {
  double lambda = 1.0;  ///< road model w[k+1] = lambda w[k], in (0, 1]
  /// Standard deviation of each wheel's road-height change over one step [m]. A 5 cm, 5 m cosine bump
  /// at 72 km/h changes the road by up to 1.6 mm per 5 ms step.
  double road_noise = 1e-3;
  /// Standard deviation of each car state's change over one step not explained by the model, as a
  /// fraction of the state's typical magnitude [-] (>= 0).
  double state_noise = 1e-3;
  /// Standard deviation of each damper's force about c z_def_dot over one step [N] (>= 0): the part of
  /// the model a real (nonlinear, lagging) damper gets most wrong.
  double force_noise = 0.0;
  /// The force law of the car's dampers, when it is the ER damper's (model/er_damper_law.hpp): the filter
  /// then models each damper by its secant damping F(d, z, v) / v at the estimated deflection and rate,
  /// the duty cycle d that of the damping applied (its equivalent damping at the reference rate). None:
  /// F = c v with the damping applied.
  std::optional<model::ErDamperLaw> er_damper = std::nullopt;
  double noise_accel = 0.05;     ///< sigma of each body accelerometer [m/s^2]
  double noise_position = 5e-4;  ///< sigma of each position sensor [m]
  /// Prior standard deviation at reset, as a multiple of each state's typical magnitude [-].
  double initial_spread = 1.0;
  /// Typical magnitudes of the 18 states (default_state_scale()): the filter computes in x / scale,
  /// where its covariance has entries of order one.
  AugmentedVector state_scale = default_state_scale();

  /// Throws std::invalid_argument naming the setting when a value is out of range.
  void validate() const;
};

/// Sensor noise levels per measurement (8): accelerations first, then the four positions.
OutputVector noise_levels(const KalmanSettings& settings);

}  // namespace semiactive::observer
