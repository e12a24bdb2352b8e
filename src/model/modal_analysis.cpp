#include "semiactive/model/modal_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>

#include <Eigen/Eigenvalues>

namespace semiactive::model {

namespace {

std::string mode_name(const Eigen::Matrix<std::complex<double>, kPositions, 1>& shape,
                      const std::vector<double>& share) {
  const double body = share[0] + share[1] + share[2];
  if (body >= 0.5) {
    const int dominant = static_cast<int>(std::max_element(share.begin(), share.begin() + 3) - share.begin());
    static const char* names[] = {"heave", "roll", "pitch"};
    return names[dominant];
  }
  const bool front = share[3] + share[4] >= share[5] + share[6];
  const int left = front ? state::wheel_fl : state::wheel_fl + 2;
  // Left and right wheels moving together (bounce) or against each other (tramp).
  const bool in_phase = std::real(shape(left) * std::conj(shape(left + 1))) >= 0.0;
  return std::string("wheel hop (") + (front ? "front" : "rear") + ", " + (in_phase ? "bounce" : "tramp") +
         ")";
}

}  // namespace

std::vector<Mode> passive_modes(const FullCarModel& model) {
  Eigen::EigenSolver<StateMatrix> solver(model.A());
  const auto& values = solver.eigenvalues();
  const auto& vectors = solver.eigenvectors();
  const auto& mass = model.mass_matrix().diagonal();
  std::vector<Mode> modes;
  for (int i = 0; i < kStates; ++i) {
    const std::complex<double> lambda = values(i);
    if (lambda.imag() < 0.0) continue;  // one of each complex pair
    const Eigen::Matrix<std::complex<double>, kPositions, 1> shape = vectors.col(i).head<kPositions>();
    std::vector<double> share(kPositions);
    double total = 0.0;
    for (int j = 0; j < kPositions; ++j) {
      share[j] = mass(j) * std::norm(shape(j));
      total += share[j];
    }
    for (double& s : share) s /= total;
    Mode m;
    m.name = mode_name(shape, share);
    if (lambda.imag() == 0.0) m.name += " (overdamped)";
    m.frequency_hz = std::abs(lambda) / (2.0 * std::numbers::pi);
    m.damped_frequency_hz = lambda.imag() / (2.0 * std::numbers::pi);
    m.damping_ratio = -lambda.real() / std::abs(lambda);
    m.energy_share = share;
    modes.push_back(std::move(m));
  }
  std::sort(modes.begin(), modes.end(),
            [](const Mode& a, const Mode& b) { return a.frequency_hz < b.frequency_hz; });
  return modes;
}

}  // namespace semiactive::model
