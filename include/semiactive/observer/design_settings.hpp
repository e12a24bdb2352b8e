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

/// How the design treats the damping command c in [c_min, c_max] per corner. Online the observer forms
/// its input from its own deflection-rate estimate, so its error matrix is that of the model at the
/// applied c (docs/observer.md, "Robustness to the damping"):
///   nominal:   the LMIs at c_nom only (the default; no guarantee elsewhere: in the default disk every
///              vertex is still Schur stable, in faster disks the estimate can diverge in closed loop);
///   robust:    one filter gain M for the 16 vertices c in {c_min, c_max}^4, common Lyapunov matrix P;
///   scheduled: a gain M(c) interpolated online from vertex designs (GainSchedule), common P, the disk
///              LMI at every vertex: much less conservative than one gain.
enum class DampingDesign { nominal, robust, scheduled };
std::string_view to_string(DampingDesign design);
/// Throws std::invalid_argument for a name other than "nominal", "robust" or "scheduled".
DampingDesign parse_damping_design(std::string_view name);

/// The parametrisation of a scheduled gain (GainSchedule):
///   affine:      M(c) = M_0 + sum_j theta_j M_j, theta_j = (c_j - c_nom_j) / (c_max - c_min): 5 matrices;
///   multilinear: M(c) = sum_i alpha_i(c) M_i over the 16 vertices, alpha_i the multilinear coordinates
///                of c in the damping box: 16 matrices (a larger SDP, see docs/observer.md).
enum class ScheduleKind { affine, multilinear };
std::string_view to_string(ScheduleKind kind);
/// Throws std::invalid_argument for a name other than "affine" or "multilinear".
ScheduleKind parse_schedule_kind(std::string_view name);

/// Typical magnitudes of the 18 augmented states, the units the design works in: heave and wheels
/// 0.01 m, roll and pitch 0.01 rad, heave rate 0.1 m/s, roll and pitch rates 0.1 rad/s, wheel rates
/// 0.5 m/s, road 0.01 m. They make the SDP well conditioned and weight the H2 error.
AugmentedVector default_state_scale();

struct DesignSettings {
  double lambda = 1.0;  ///< road model w[k+1] = lambda w[k], in (0, 1]
  double mu = 0.35;     ///< centre of the pole disk (real axis)
  /// varrho, radius of the pole disk (reach mu + varrho = 0.95). The robust and scheduled designs are
  /// infeasible in (0.35, 0.6) and need --radius 0.64 (reach 0.99), which is too slow in the loop
  /// (docs/observer.md, "In the loop").
  double radius = 0.6;
  double noise_accel = 0.05;     ///< sigma of each body accelerometer [m/s^2]
  double noise_position = 5e-4;  ///< sigma of each position sensor (wheel displacement or deflection) [m]
  DesignMethod method = DesignMethod::lmi;
  /// lmi: how the damping range is handled (nominal, robust, scheduled; see DampingDesign). The default
  /// is nominal: in closed loop its estimates are the best measured (the guaranteed designs need the
  /// slower disk 0.35/0.64); riccati always designs at c_nom (checked at the vertices).
  DampingDesign damping = DampingDesign::nominal;
  ScheduleKind schedule = ScheduleKind::affine;  ///< scheduled: the gain's parametrisation in c
  /// robust / scheduled: the H2 LMIs at every vertex (gamma bounds every vertex's H2 norm) instead of
  /// at c_nom only (gamma bounds the nominal H2 norm; the SDP has 18 instead of 48 blocks).
  bool h2_at_vertices = false;
  int interior_samples = 200;    ///< random interior points of the damping box checked after the design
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
