// The Riccati cross-check: a Kalman predictor on the disk-scaled pair. If A_d - L C_d is Schur stable
// for A_d = (A_s - mu I)/varrho, C_d = C_s/varrho, then A_s - L C_s = mu I + varrho (A_d - L C_d) has
// its poles in the disk (mu, varrho): the same L serves the observer.
#include <cmath>
#include <stdexcept>
#include <string>

#include "semiactive/observer_design/observer_design.hpp"

namespace semiactive::observer_design {

// The design works on the online observer's model, gains and settings throughout.
using namespace observer;

GainMatrix solve_riccati_gain(const ScaledModel& scaled, double mu, double radius, double q) {
  constexpr int n = kAugmentedStates;
  const AugmentedMatrix Ad = (scaled.A - mu * AugmentedMatrix::Identity()) / radius;
  const AugmentedOutputMatrix Cd = scaled.C / radius;
  // Filter DARE X = Ad X Ad' - Ad X Cd' (Cd X Cd' + I)^-1 Cd X Ad' + q I is the control DARE of
  // (Ad', Cd'). Doubling (SDA): A <- A W^-1 A, G <- G + A W^-1 G A', H <- H + A' H W^-1 A, W = I + G H.
  AugmentedMatrix A = Ad.transpose();
  AugmentedMatrix G = Cd.transpose() * Cd;
  AugmentedMatrix H = q * AugmentedMatrix::Identity();
  const AugmentedMatrix I = AugmentedMatrix::Identity();
  bool converged = false;
  for (int iteration = 0; iteration < 200 && !converged; ++iteration) {
    const Eigen::PartialPivLU<AugmentedMatrix> W(I + G * H);
    const AugmentedMatrix WA = W.solve(A);
    const AugmentedMatrix WG = W.solve(G);
    const AugmentedMatrix H_next = H + A.transpose() * H * WA;
    G = G + A * WG * A.transpose();
    A = A * WA;
    G = 0.5 * (G + G.transpose()).eval();
    const double change = (H_next - H).norm();
    H = 0.5 * (H_next + H_next.transpose());
    if (!H.allFinite()) break;
    converged = change <= 1e-13 * std::max(1.0, H.norm());
  }
  if (!converged)
    throw std::runtime_error("observer Riccati design: the doubling iteration did not converge");
  const AugmentedMatrix& X = H;
  const Eigen::Matrix<double, kOutputs, kOutputs> S =
      Cd * X * Cd.transpose() + Eigen::Matrix<double, kOutputs, kOutputs>::Identity();
  const GainMatrix L = (S.ldlt().solve(Cd * X * Ad.transpose())).transpose();
  // The residual of the equation itself, relative to X.
  const AugmentedMatrix residual = Ad * X * Ad.transpose() - L * S * L.transpose() + q * I - X;
  if (residual.norm() > 1e-8 * std::max(1.0, X.norm())) {
    throw std::runtime_error("observer Riccati design: residual " + std::to_string(residual.norm()) +
                             " of the Riccati equation too large");
  }
  if ((Ad - L * Cd).eigenvalues().cwiseAbs().maxCoeff() >= 1.0) {
    throw std::runtime_error("observer Riccati design: the solution is not stabilising");
  }
  (void)n;
  return L;
}

}  // namespace semiactive::observer_design
