#pragma once
/// Settings of the offline observer design.
#include <string_view>

#include "semiactive/observer/augmented_model.hpp"

namespace semiactive::observer {

/// lmi: the H2 / D-stability LMIs solved by CSDP. riccati: a Kalman design on the scaled pair
/// ((A_obs - mu I)/varrho, C_obs/varrho), no SDP (the cross-check and the fallback).
enum class DesignMethod { lmi, riccati };
std::string_view to_string(DesignMethod method);
/// Throws std::invalid_argument for a name other than "lmi" or "riccati".
DesignMethod parse_design_method(std::string_view name);

/// Typical magnitudes of the 18 augmented states, the units the design works in: heave and wheels
/// 0.01 m, roll and pitch 0.01 rad, heave rate 0.1 m/s, roll and pitch rates 0.1 rad/s, wheel rates
/// 0.5 m/s, road 0.01 m. They make the SDP well conditioned and weight the H2 error.
AugmentedVector default_state_scale();

struct DesignSettings {
  double lambda = 1.0;           ///< road model w[k+1] = lambda w[k], in (0, 1]
  double mu = 0.35;              ///< centre of the pole disk (real axis)
  double radius = 0.6;           ///< varrho, radius of the pole disk (reach mu + varrho = 0.95)
  double noise_accel = 0.05;     ///< sigma of each body accelerometer [m/s^2]
  double noise_position = 5e-4;  ///< sigma of each position sensor (wheel displacement or deflection) [m]
  DesignMethod method = DesignMethod::lmi;
  /// lmi: one common P for the 16 damping vertices c in {c_min, c_max}^4 (the disk and H2 LMIs at each
  /// A(c), C(c), see damping_vertices), so the error stays in the disk however the controller switches
  /// the damping (the observer forms its input from its own deflection-rate estimate). false: the
  /// nominal design at c_nom only, which can diverge in closed loop (docs/observer.md). Both methods
  /// check the vertices after the design; only the robust LMI guarantees them. Not yet the default:
  /// with the default disk the robust LMIs are infeasible (a reach of 0.99, radius 0.64, is feasible)
  /// and CSDP takes about 20 s for the 33 blocks (docs/observer.md).
  bool robust_damping = false;
  bool fallback = true;          ///< lmi: use the Riccati design when CSDP fails (recorded in the gain)
  double riccati_weight = 1e-5;  ///< riccati: process noise q I in scaled units (small: near the H2 optimum)
  double lmi_margin = 1e-7;      ///< lmi: every LMI block >= margin I (strict feasibility)
  AugmentedVector state_scale = default_state_scale();

  /// Throws std::invalid_argument naming the setting when a value is out of range.
  void validate() const;
};

/// Sensor noise levels per measurement (8): accelerations first, then the four positions.
OutputVector noise_levels(const DesignSettings& settings);

}  // namespace semiactive::observer
