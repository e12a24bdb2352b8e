#include "semiactive/observer/design_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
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

Eigen::Matrix<double, model::kCorners, kAugmentedStates> deflection_rate_map(const model::FullCarModel& car) {
  Eigen::Matrix<double, model::kCorners, kAugmentedStates> Ev =
      Eigen::Matrix<double, model::kCorners, kAugmentedStates>::Zero();
  Ev.middleCols<model::kPositions>(model::state::velocity) = car.deflection_map();
  return Ev;
}

DampingVertex damping_model(const AugmentedModel& model, const model::FullCarModel& car,
                            const model::CornerVector& c) {
  const DampingBox box = damping_box(car);
  const Eigen::Matrix<double, model::kCorners, kAugmentedStates> Ev = deflection_rate_map(car);
  DampingVertex v;
  v.c = c;
  const Eigen::Matrix<double, model::kCorners, kAugmentedStates> K = (c - box.c_nom).asDiagonal() * Ev;
  v.A = model.A + model.B * K;
  v.C = model.C + model.D * K;
  return v;
}

std::vector<DampingVertex> damping_vertices(const AugmentedModel& model, const model::FullCarModel& car) {
  const DampingBox box = damping_box(car);
  std::vector<DampingVertex> vertices;
  for (int index = 0; index < (1 << model::kCorners); ++index)
    vertices.push_back(damping_model(model, car, box_vertex(box, index)));
  return vertices;
}

GainMatrix filter_gain_at(const ObserverGain& gain, const AugmentedModel& model,
                          const model::CornerVector& c) {
  if (gain.filter_gains.empty()) return model.A.partialPivLu().solve(gain.L);
  if (gain.damping != DampingDesign::scheduled) return gain.filter_gains.front();
  ScheduleWeights w;
  schedule_weights(gain.schedule, gain.box, c, w);
  GainMatrix M = GainMatrix::Zero();
  for (std::size_t g = 0; g < gain.filter_gains.size(); ++g)
    M += w(static_cast<int>(g)) * gain.filter_gains[g];
  return M;
}

AugmentedMatrix filtered_error_matrix(const DampingVertex& at, const GainMatrix& M) {
  return (AugmentedMatrix::Identity() - M * at.C) * at.A;
}

double filtered_h2_norm(const DampingVertex& at, const GainMatrix& M, const OutputVector& noise,
                        const AugmentedVector& state_scale) {
  const AugmentedMatrix T = state_scale.asDiagonal();
  const AugmentedMatrix Tinv = state_scale.cwiseInverse().asDiagonal();
  const AugmentedMatrix closed = Tinv * filtered_error_matrix(at, M) * T;
  const GainMatrix B = Tinv * M * noise.asDiagonal();
  if (closed.eigenvalues().cwiseAbs().maxCoeff() >= 1.0) return std::numeric_limits<double>::infinity();
  const Eigen::MatrixXd X =
      solve_discrete_lyapunov(closed, Eigen::MatrixXd::Identity(kAugmentedStates, kAugmentedStates));
  return std::sqrt((B.transpose() * X * B).trace());
}

VertexCheck check_vertices(const std::vector<DampingVertex>& vertices, const ObserverGain& gain,
                           const AugmentedModel& model, double mu) {
  VertexCheck check;
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    const GainMatrix M = filter_gain_at(gain, model, vertices[i].c);
    const Eigen::EigenSolver<AugmentedMatrix> solver(filtered_error_matrix(vertices[i], M), false);
    double radius = 0.0, distance = 0.0;
    for (int k = 0; k < kAugmentedStates; ++k) {
      const std::complex<double> z = solver.eigenvalues()(k);
      radius = std::max(radius, std::abs(z));
      distance = std::max(distance, std::abs(z - mu));
    }
    if (!std::isfinite(radius)) radius = std::numeric_limits<double>::infinity();
    check.radii.push_back(radius);
    if (!(radius <= check.worst_radius) || check.worst_radius_vertex < 0) {
      check.worst_radius = radius;
      check.worst_radius_vertex = static_cast<int>(i);
      check.worst_c = vertices[i].c;
    }
    check.worst_disk_distance = std::max(check.worst_disk_distance, distance);
  }
  return check;
}

std::vector<DampingVertex> sample_damping_box(const AugmentedModel& model, const model::FullCarModel& car,
                                              int count, unsigned seed) {
  const DampingBox box = damping_box(car);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> damping(box.c_min, box.c_max);
  std::vector<DampingVertex> points;
  for (int k = 0; k < count; ++k) {
    model::CornerVector c;
    for (int j = 0; j < model::kCorners; ++j) c(j) = damping(rng);
    points.push_back(damping_model(model, car, c));
  }
  return points;
}

}  // namespace semiactive::observer
