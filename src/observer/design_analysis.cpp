#include "semiactive/observer/design_analysis.hpp"

#include <algorithm>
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

std::vector<DampingVertex> damping_vertices(const AugmentedModel& model, const model::FullCarModel& car) {
  const model::CornerValues nominal = car.parameters().nominal_damping();
  const model::CornerVector c_nom(nominal[0], nominal[1], nominal[2], nominal[3]);
  const double c_min = car.parameters().damper.c_min, c_max = car.parameters().damper.c_max;
  Eigen::Matrix<double, model::kCorners, kAugmentedStates> Ev =
      Eigen::Matrix<double, model::kCorners, kAugmentedStates>::Zero();
  Ev.middleCols<model::kPositions>(model::state::velocity) = car.deflection_map();
  std::vector<DampingVertex> vertices;
  for (int index = 0; index < (1 << model::kCorners); ++index) {
    DampingVertex v;
    for (int corner = 0; corner < model::kCorners; ++corner)
      v.c(corner) = (index >> corner) & 1 ? c_max : c_min;
    const Eigen::Matrix<double, model::kCorners, kAugmentedStates> K = (v.c - c_nom).asDiagonal() * Ev;
    v.A = model.A + model.B * K;
    v.C = model.C + model.D * K;
    vertices.push_back(v);
  }
  return vertices;
}

VertexCheck check_vertices(const std::vector<DampingVertex>& vertices, const GainMatrix& L, double mu) {
  VertexCheck check;
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    const Eigen::EigenSolver<AugmentedMatrix> solver(vertices[i].A - L * vertices[i].C, false);
    double radius = 0.0, distance = 0.0;
    for (int k = 0; k < kAugmentedStates; ++k) {
      const std::complex<double> z = solver.eigenvalues()(k);
      radius = std::max(radius, std::abs(z));
      distance = std::max(distance, std::abs(z - mu));
    }
    if (!(radius <= check.worst_radius) || check.worst_radius_vertex < 0) {
      check.worst_radius = radius;
      check.worst_radius_vertex = static_cast<int>(i);
      check.worst_c = vertices[i].c;
    }
    check.worst_disk_distance = std::max(check.worst_disk_distance, distance);
  }
  return check;
}

}  // namespace semiactive::observer
