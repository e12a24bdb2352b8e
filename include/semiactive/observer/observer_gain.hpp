#pragma once
/// The result of an observer design: the predictor gain and the figures that describe it.
#include <complex>
#include <limits>
#include <string>
#include <vector>

#include "semiactive/observer/augmented_model.hpp"
#include "semiactive/observer/design_settings.hpp"

namespace semiactive::observer {

struct ObserverGain {
  /// Predictor gain (18 x 8, state units per measurement unit) of the slides' observer
  ///   xa_hat[k+1] = A_obs xa_hat[k] + B_obs u[k] + L (y[k] - C_obs xa_hat[k] - D u[k]).
  GainMatrix L = GainMatrix::Zero();
  std::string vehicle;                        ///< vehicle name the gain was designed for
  double ts = model::kDefaultSamplingPeriod;  ///< [s]
  model::MeasurementSet set = model::MeasurementSet::slides;
  double lambda = 1.0;
  double mu = 0.0;              ///< disk centre
  double radius = 1.0;          ///< disk radius varrho
  double noise_accel = 0.0;     ///< [m/s^2]
  double noise_position = 0.0;  ///< [m]
  DesignMethod method = DesignMethod::lmi;
  std::string solver_status;  ///< e.g. "CSDP: success (0)"
  /// H2 bound from the design (LMI: sqrt(trace R)); for Riccati the computed H2 norm. From the
  /// normalised sensor noise to the scaled estimation error (see state_scale).
  double gamma = 0.0;
  double h2_norm = 0.0;        ///< H2 norm of the same channel from the discrete Lyapunov equation
  double pole_radius = 0.0;    ///< max |z| over the poles of A_obs - L C_obs
  double disk_distance = 0.0;  ///< max |z - mu| over the poles (< radius)
  std::vector<std::complex<double>> poles;  ///< 18 eigenvalues of A_obs - L C_obs
  /// Designed robust over the damping range (one P for the 16 vertices c in {c_min, c_max}^4).
  bool robust_damping = false;
  /// max over the 16 damping vertices of the spectral radius of A(c) - L C(c) (< 1: the error decays
  /// for any switching of the damping only if the design was robust; NaN when not checked, e.g. an
  /// old gain file), and of max |z - mu|.
  double vertex_radius = std::numeric_limits<double>::quiet_NaN();
  double vertex_disk_distance = std::numeric_limits<double>::quiet_NaN();
  AugmentedVector state_scale = default_state_scale();
};

}  // namespace semiactive::observer
