#pragma once
/// Offline design of the extended observer gain, by LMIs (CSDP) or by a Riccati equation.
///
/// Both work in scaled coordinates: x_s = T^-1 xa (T = diag(state_scale)), y_s = F^-1 y
/// (F = diag(noise levels)), so A_s = T^-1 A_obs T, C_s = F^-1 C_obs T, the noise is unit variance
/// and L = T L_s F^-1.
///
/// LMI (after the slides' "Problem Solution", with Y = P L_s and one Lyapunov matrix P for both aims):
///   [[P, N_d'], [N_d, P]] > 0,  N_d = (P A_s - Y C_s - mu P)/varrho   (poles of A_s - L_s C_s in the disk)
///   [[P - I, N'], [N, P]] > 0,  N = P A_s - Y C_s                      (P >= observability Gramian)
///   [[R, Y'], [Y, P]] > 0                                              (R >= L_s' P L_s)
///   minimise trace(R):  ||T_{e nu}||_2^2 <= trace(L_s' X L_s) <= trace(R) = gamma^2.
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "semiactive/model/full_car_model.hpp"
#include "semiactive/observer/augmented_model.hpp"
#include "semiactive/observer/design_analysis.hpp"
#include "semiactive/observer/design_settings.hpp"
#include "semiactive/observer/detectability.hpp"
#include "semiactive/observer/observer_gain.hpp"

namespace semiactive::observer_design {

/// The augmented model in the design's scaled coordinates.
struct ScaledModel {
  observer::AugmentedMatrix A;        ///< T^-1 A_obs T
  observer::AugmentedOutputMatrix C;  ///< F^-1 C_obs T
  observer::AugmentedVector T;        ///< state scale (18)
  observer::OutputVector F;           ///< noise levels (8)
  /// Vertex designs (robust, scheduled): the LMIs are written at each vertex i on the pair
  /// (A_vertices[i], C_vertices[i]) with the gain variable Y(i) = sum_g vertex_weights[i][g] Y_g of the
  /// `gains` gain variables (robust: 1 gain, weight 1). Empty: the nominal design at (A, C).
  std::vector<observer::AugmentedMatrix> A_vertices;
  std::vector<observer::AugmentedOutputMatrix> C_vertices;
  std::vector<std::vector<double>> vertex_weights;
  int gains = 1;
  /// Vertex designs: the H2 LMIs at every vertex (true), or once at (A, C) with the gain
  /// sum_g nominal_weights[g] Y_g (false).
  bool h2_at_vertices = true;
  std::vector<double> nominal_weights;
};
ScaledModel scale(const observer::AugmentedModel& model, const observer::DesignSettings& settings);
/// The robust or scheduled design in the observer's filtered form: the error e[k|k] =
/// (I - M C(c)) A(c) e[k-1|k-1], so the LMIs are written on the pairs (A(c_i), C(c_i) A(c_i)) at the
/// vertices (and (A_obs, C_obs A_obs) for the nominal H2 part), with Y = P M_s; gains and weights from
/// settings.damping and settings.schedule.
ScaledModel scale_filtered(const observer::AugmentedModel& model, const model::FullCarModel& car,
                           const std::vector<observer::DampingVertex>& vertices,
                           const observer::DesignSettings& settings);

/// The SDP's solution in scaled coordinates, and the smallest eigenvalue of each LMI block.
struct LmiSolution {
  int csdp_code = -1;  ///< easy_sdp's return code (0 success, 3 partial success, ...)
  std::string status;  ///< readable
  double primal_objective = 0.0, dual_objective = 0.0;
  observer::AugmentedMatrix P;  ///< 18 x 18
  observer::GainMatrix Y;       ///< 18 x 8 (vertex designs: the gain at the nominal weights, or Y_0)
  Eigen::Matrix<double, observer::kOutputs, observer::kOutputs> R;  ///< 8 x 8
  observer::GainMatrix L_scaled;                                    ///< P^-1 Y
  std::vector<observer::GainMatrix> Y_gains;                  ///< every gain variable Y_g (vertex designs)
  std::vector<observer::GainMatrix> L_gains_scaled;           ///< P^-1 Y_g
  int variables = 0, blocks = 0;                              ///< size of the SDP
  double gamma = 0.0;                                         ///< sqrt(trace R)
  Eigen::Vector3d min_eigenvalues = Eigen::Vector3d::Zero();  ///< disk, H2 and R blocks (min over vertices)
  int vertices = 1;                                           ///< model instances the LMIs were written at
  double seconds = 0.0;                                       ///< wall time of the CSDP solve
};

/// True when semiactive was built with CSDP (SEMIACTIVE_WITH_CSDP): else solve_h2_lmi throws, and only
/// the Riccati design is available.
bool lmi_design_available() noexcept;

/// Solves the LMIs with CSDP (no detectability check: design_observer does that). Throws
/// std::runtime_error when CSDP cannot be run or semiactive was built without it; a failed solve is
/// reported in csdp_code/status.
LmiSolution solve_h2_lmi(const ScaledModel& scaled, const observer::DesignSettings& settings);

/// Smallest eigenvalues of the three LMI blocks at (P, Y, R) (positive when the LMIs hold); with
/// vertices, the disk and H2 blocks are the smallest over the vertices.
Eigen::Vector3d lmi_min_eigenvalues(const ScaledModel& scaled, double mu, double radius,
                                    const observer::AugmentedMatrix& P, const observer::GainMatrix& Y,
                                    const Eigen::Matrix<double, observer::kOutputs, observer::kOutputs>& R);
/// The same with every gain variable Y_g (vertex designs).
Eigen::Vector3d lmi_min_eigenvalues(const ScaledModel& scaled, double mu, double radius,
                                    const observer::AugmentedMatrix& P,
                                    const std::vector<observer::GainMatrix>& Y,
                                    const Eigen::Matrix<double, observer::kOutputs, observer::kOutputs>& R);

/// The stabilising solution of the filter Riccati equation on the scaled pair
/// (A_d, C_d) = ((A_s - mu I)/varrho, C_s/varrho) with process noise q I and unit measurement noise,
/// by the structure-preserving doubling algorithm; returns L_s = A_d X C_d' (C_d X C_d' + I)^-1.
/// Throws std::runtime_error when the iteration does not converge.
observer::GainMatrix solve_riccati_gain(const ScaledModel& scaled, double mu, double radius, double q);

/// Builds the augmented model, checks detectability (throws std::invalid_argument with the report's
/// message when the disk cannot be reached), designs by the chosen method (LMI: nominal, robust or
/// scheduled over the 16 damping vertices per settings.damping; falls back to Riccati, a nominal design,
/// when CSDP fails and settings.fallback), then checks the gain independently: the nominal poles
/// strictly in the disk, the Lyapunov H2 norm <= gamma (nominal: predictor error; robust and scheduled:
/// the filtered error at c_nom, or the worst vertex with h2_at_vertices), and the observer's error matrix
/// (I - M(c) C(c)) A(c) at the 16 vertices (vertex_radii) and at settings.interior_samples random points
/// of the damping box (sampled_radius). A robust or scheduled gain must keep every vertex strictly inside
/// the disk (else std::runtime_error); a nominal gain that leaves a vertex unstable is kept with a
/// "WARNING: ... vertex" note naming the worst vertex in solver_status. Throws std::runtime_error when a
/// check fails.
observer::ObserverGain design_observer(const model::FullCarModel& car, double ts, model::MeasurementSet set,
                                       const observer::DesignSettings& settings);
observer::ObserverGain design_observer(const model::FullCarModel& car, const model::DiscreteModel& discrete,
                                       const observer::DesignSettings& settings);

}  // namespace semiactive::observer_design
