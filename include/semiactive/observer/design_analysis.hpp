#pragma once
/// Independent checks of an observer gain: poles, disk membership, H2 norm by a Lyapunov equation.
#include <complex>
#include <vector>

#include <Eigen/Dense>

#include "semiactive/model/full_car_model.hpp"
#include "semiactive/observer/augmented_model.hpp"
#include "semiactive/observer/observer_gain.hpp"

namespace semiactive::observer {

/// Solves X = A' X A + Q (A square, Schur stable) through the Kronecker form; throws
/// std::runtime_error when A is not stable.
Eigen::MatrixXd solve_discrete_lyapunov(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q);

/// Eigenvalues of A_obs - L C_obs (18).
std::vector<std::complex<double>> error_poles(const AugmentedModel& model, const GainMatrix& L);

/// H2 norm of e[k+1] = (A_obs - L C_obs) e[k] - L F nu[k], z = T^-1 e, with F = diag(noise) (8) and
/// T = diag(state_scale) (18): from unit-variance sensor noise to the scaled estimation error,
/// sqrt(trace(B' X B)) with X the observability Gramian. Infinity when A_obs - L C_obs is unstable.
double h2_norm(const AugmentedModel& model, const GainMatrix& L, const OutputVector& noise,
               const AugmentedVector& state_scale);

/// One vertex of the damping polytope. Online the observer forms u = (c - c_nom) .* rho_hat from its own
/// deflection-rate estimate, so its predictor error obeys e+ = (A(c) - L C(c)) e with
///   A(c) = A_obs + B_obs diag(c - c_nom) E_v,   C(c) = C_obs + D diag(c - c_nom) E_v,
/// E_v (4 x 18) the map of the augmented state to the four deflection rates: the error matrix of the
/// model at damping c, affine in c, so its values at the 16 corners c in {c_min, c_max}^4 span it.
struct DampingVertex {
  model::CornerVector c;    ///< damping per corner [N s/m]
  AugmentedMatrix A;        ///< A(c)
  AugmentedOutputMatrix C;  ///< C(c)
};

/// E_v: the map of the augmented state [x; w] to the four deflection rates (zero on the road).
Eigen::Matrix<double, model::kCorners, kAugmentedStates> deflection_rate_map(const model::FullCarModel& car);

/// The model at damping c (any c, not only a vertex).
DampingVertex damping_model(const AugmentedModel& model, const model::FullCarModel& car,
                            const model::CornerVector& c);

/// The 16 vertices c in {c_min, c_max}^4 (corner i at c_max when bit i of the index is set), with the
/// car's damper range and nominal damping.
std::vector<DampingVertex> damping_vertices(const AugmentedModel& model, const model::FullCarModel& car);

/// The filter gain the online observer uses at damping c: M(c) from the gain's filter gains (robust,
/// scheduled), or A_obs^-1 L (nominal gains, c-independent).
GainMatrix filter_gain_at(const ObserverGain& gain, const AugmentedModel& model,
                          const model::CornerVector& c);

/// The observer's filtered error matrix at damping c, e[k|k] = (I - M C(c)) A(c) e[k-1|k-1] (the
/// update of ExtendedObserver with the model at c); similar to A(c) - L C(c) with L = A(c) M.
AugmentedMatrix filtered_error_matrix(const DampingVertex& at, const GainMatrix& M);

/// H2 norm of the filtered error e[k|k] = Phi e[k-1|k-1] - M F nu[k], z = T^-1 e, Phi = (I - M C) A of
/// the model `at`: from unit-variance sensor noise to the scaled error. Infinity when Phi is unstable.
double filtered_h2_norm(const DampingVertex& at, const GainMatrix& M, const OutputVector& noise,
                        const AugmentedVector& state_scale);

/// The observer's error matrix checked at a set of dampings (the 16 vertices, or samples): the
/// largest spectral radius, the largest distance of a pole from mu, the point where the radius is
/// largest, and the radius at each point.
struct VertexCheck {
  double worst_radius = 0.0;         ///< max over the points of max |z|
  double worst_disk_distance = 0.0;  ///< max over the points of max |z - mu|
  int worst_radius_vertex = -1;
  model::CornerVector worst_c = model::CornerVector::Zero();  ///< damping of the worst-radius point
  std::vector<double> radii;                                  ///< max |z| at each point
};
VertexCheck check_vertices(const std::vector<DampingVertex>& vertices, const ObserverGain& gain,
                           const AugmentedModel& model, double mu);

/// `count` points drawn uniformly in the damping box (seeded: reproducible).
std::vector<DampingVertex> sample_damping_box(const AugmentedModel& model, const model::FullCarModel& car,
                                              int count, unsigned seed = 12345);

}  // namespace semiactive::observer
