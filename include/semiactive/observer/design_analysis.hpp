#pragma once
/// Independent checks of an observer gain: poles, disk membership, H2 norm by a Lyapunov equation.
#include <complex>
#include <vector>

#include <Eigen/Dense>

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

}  // namespace semiactive::observer
