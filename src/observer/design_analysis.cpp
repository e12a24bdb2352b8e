#include "semiactive/observer/design_analysis.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <unsupported/Eigen/KroneckerProduct>

namespace semiactive::observer {

Eigen::MatrixXd solve_discrete_lyapunov(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q) {
  const Eigen::Index n = A.rows();
  if (A.eigenvalues().cwiseAbs().maxCoeff() >= 1.0) {
    throw std::runtime_error("discrete Lyapunov equation: A is not Schur stable");
  }
  // vec(A' X A) = kron(A', A') vec(X)
  const Eigen::MatrixXd K =
      Eigen::MatrixXd::Identity(n * n, n * n) - Eigen::kroneckerProduct(A.transpose(), A.transpose()).eval();
  const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(Q.data(), n * n);
  const Eigen::VectorXd x = K.partialPivLu().solve(q);
  Eigen::MatrixXd X = Eigen::Map<const Eigen::MatrixXd>(x.data(), n, n);
  return 0.5 * (X + X.transpose());
}

std::vector<std::complex<double>> error_poles(const AugmentedModel& model, const GainMatrix& L) {
  const AugmentedMatrix closed = model.A - L * model.C;
  const Eigen::EigenSolver<AugmentedMatrix> solver(closed, false);
  std::vector<std::complex<double>> poles(kAugmentedStates);
  for (int i = 0; i < kAugmentedStates; ++i) poles[i] = solver.eigenvalues()(i);
  return poles;
}

double h2_norm(const AugmentedModel& model, const GainMatrix& L, const OutputVector& noise,
               const AugmentedVector& state_scale) {
  const AugmentedMatrix T = state_scale.asDiagonal();
  const AugmentedMatrix Tinv = state_scale.cwiseInverse().asDiagonal();
  const AugmentedMatrix closed = Tinv * (model.A - L * model.C) * T;  // scaled error dynamics
  const GainMatrix B = Tinv * L * noise.asDiagonal();                 // unit noise -> scaled error
  if (closed.eigenvalues().cwiseAbs().maxCoeff() >= 1.0) return std::numeric_limits<double>::infinity();
  const Eigen::MatrixXd X =
      solve_discrete_lyapunov(closed, Eigen::MatrixXd::Identity(kAugmentedStates, kAugmentedStates));
  return std::sqrt((B.transpose() * X * B).trace());
}

}  // namespace semiactive::observer
