#pragma once
/// The result of an observer design: the predictor gain and the figures that describe it.
#include <complex>
#include <limits>
#include <string>
#include <vector>

#include "semiactive/observer/augmented_model.hpp"
#include "semiactive/observer/design_settings.hpp"
#include "semiactive/observer/gain_schedule.hpp"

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
  /// How the design treated the damping range (nominal: c_nom only; robust: one filter gain for the 16
  /// vertices; scheduled: M(c) interpolated from filter_gains, see gain_schedule.hpp).
  DampingDesign damping = DampingDesign::nominal;
  ScheduleKind schedule = ScheduleKind::affine;  ///< scheduled: the parametrisation of M(c)
  /// Filter gains (18 x 8 each, state units per measurement unit) of the online update
  /// xa[k|k] = xa[k|k-1] + M(c) (y[k] - C(c) xa[k|k-1]): robust 1 (M), scheduled schedule_size(schedule)
  /// (M(c) = sum_g w_g(c) filter_gains[g]); nominal: empty (the observer uses M = A_obs^-1 L). With
  /// filter gains, L = A_obs M(c_nom), the slides' predictor gain at nominal damping.
  std::vector<GainMatrix> filter_gains;
  DampingBox box;  ///< the damping box the filter gains were designed for (checked against the car)
  bool robust_damping() const noexcept { return damping != DampingDesign::nominal; }
  /// Worst over the 16 damping vertices of the spectral radius of the observer's error matrix
  /// (I - M(c) C(c)) A(c) (similar to A(c) - L(c) C(c), L(c) = A(c) M(c)), and of max |z - mu|; NaN when
  /// not checked (an old gain file). vertex_radii: per vertex (16, order of damping_vertices).
  double vertex_radius = std::numeric_limits<double>::quiet_NaN();
  double vertex_disk_distance = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> vertex_radii;
  /// The same at `interior_samples` random points of the damping box (evidence: the LMI guarantee is
  /// for the vertices).
  int interior_samples = 0;
  double sampled_radius = std::numeric_limits<double>::quiet_NaN();
  double sampled_disk_distance = std::numeric_limits<double>::quiet_NaN();
  double design_seconds = std::numeric_limits<double>::quiet_NaN();  ///< wall time of the design
  AugmentedVector state_scale = default_state_scale();
};

}  // namespace semiactive::observer
