#pragma once
/// Independent checks of an observer gain: poles, disk membership, H2 norm by a Lyapunov equation.
#include <complex>
#include <vector>

#include <Eigen/Dense>

#include "semiactive/model/full_car_model.hpp"
#include "semiactive/observer/augmented_model.hpp"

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

/// The 16 vertices c in {c_min, c_max}^4 (corner i at c_max when bit i of the index is set), with the
/// car's damper range and nominal damping.
std::vector<DampingVertex> damping_vertices(const AugmentedModel& model, const model::FullCarModel& car);

/// The gain checked at every vertex: the largest spectral radius of A(c) - L C(c), the largest
/// distance of a pole from mu, and the vertex where each is reached.
struct VertexCheck {
  double worst_radius = 0.0;         ///< max over vertices of max |z|
  double worst_disk_distance = 0.0;  ///< max over vertices of max |z - mu|
  int worst_radius_vertex = -1;
  model::CornerVector worst_c = model::CornerVector::Zero();  ///< damping of the worst-radius vertex
};
VertexCheck check_vertices(const std::vector<DampingVertex>& vertices, const GainMatrix& L, double mu);

}  // namespace semiactive::observer
