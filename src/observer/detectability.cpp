#include "semiactive/observer/detectability.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace semiactive::observer {

namespace {

std::string format_complex(std::complex<double> z) {
  std::ostringstream s;
  s.precision(6);
  s << z.real();
  if (std::abs(z.imag()) > 1e-9) s << (z.imag() < 0 ? " - " : " + ") << std::abs(z.imag()) << "j";
  return s.str();
}

}  // namespace

DetectabilityReport check_detectability(const AugmentedModel& model, double mu, double radius,
                                        const AugmentedVector& state_scale, const OutputVector& output_scale,
                                        double tolerance) {
  using Complex = std::complex<double>;
  constexpr int n = kAugmentedStates;
  const AugmentedMatrix As = state_scale.cwiseInverse().asDiagonal() * model.A * state_scale.asDiagonal();
  const AugmentedOutputMatrix Cs =
      output_scale.cwiseInverse().asDiagonal() * model.C * state_scale.asDiagonal();
  const Eigen::EigenSolver<AugmentedMatrix> eig(As, false);

  DetectabilityReport report;
  report.margin = std::numeric_limits<double>::infinity();
  std::vector<Complex> tested;
  for (int i = 0; i < n; ++i) {
    const Complex z = eig.eigenvalues()(i);
    if (std::abs(z - mu) < radius && std::abs(z) < 1.0) continue;  // already inside the disk
    if (z.imag() < -1e-12) continue;                               // its conjugate is tested
    // A repeated eigenvalue is tested once; the nullity then counts its unobservable directions.
    const bool seen = std::any_of(tested.begin(), tested.end(), [&](Complex t) {
      return std::abs(t - z) < 1e-6 * std::max(1.0, std::abs(z));
    });
    if (seen) continue;
    tested.push_back(z);

    Eigen::Matrix<Complex, n + kOutputs, n> pbh;
    pbh.topRows<n>() = z * Eigen::Matrix<Complex, n, n>::Identity() - As.cast<Complex>();
    pbh.bottomRows<kOutputs>() = Cs.cast<Complex>();
    const Eigen::JacobiSVD<Eigen::Matrix<Complex, n + kOutputs, n>> svd(pbh, Eigen::ComputeFullV);
    const auto& s = svd.singularValues();  // decreasing
    const double threshold = tolerance * std::max(1.0, s(0));
    report.margin = std::min(report.margin, s(n - 1) / std::max(1.0, s(0)));
    int nullity = 0;
    for (int k = n - 1; k >= 0 && s(k) <= threshold; --k) ++nullity;
    if (nullity == 0) continue;

    UnobservableMode mode;
    mode.eigenvalue = z;
    mode.multiplicity = nullity;
    mode.smallest_singular_value = s(n - 1);
    // Share of each state in the unobservable subspace (physical units normalised by the scale).
    Eigen::VectorXd share = Eigen::VectorXd::Zero(n);
    for (int k = n - nullity; k < n; ++k) share += svd.matrixV().col(k).cwiseAbs2();
    const double largest = share.maxCoeff();
    for (int j = 0; j < n; ++j) {
      if (share(j) > 0.01 * largest) mode.states.push_back(model.state_names[static_cast<std::size_t>(j)]);
    }
    report.modes.push_back(mode);
  }
  report.tested_eigenvalues = static_cast<int>(tested.size());
  if (tested.empty()) report.margin = 0.0;
  report.detectable = report.modes.empty();

  std::ostringstream msg;
  msg << "measurements '" << model::to_string(model.set) << "' with lambda = " << model.lambda
      << " and the disk (mu " << mu << ", radius " << radius << "): ";
  if (report.detectable) {
    msg << "detectable (" << report.tested_eigenvalues << " eigenvalues outside the disk tested, PBH margin "
        << report.margin << ")";
  } else {
    msg << "not detectable, no gain can put these modes in the disk:";
    for (const UnobservableMode& m : report.modes) {
      msg << "\n  unobservable mode at z = " << format_complex(m.eigenvalue)
          << " (|z| = " << std::abs(m.eigenvalue) << ", multiplicity " << m.multiplicity << ") involving";
      for (const std::string& s : m.states) msg << ' ' << s;
    }
    if (model.set == model::MeasurementSet::production && model.lambda == 1.0) {
      msg << "\n  with accelerations and deflections only, a common shift (and tilt) of the car and a "
             "constant "
             "road changes no measurement; use a leaky road model (--lambda < 1, e.g. 0.98) or the slides' "
             "measurement set";
    }
  }
  report.message = msg.str();
  return report;
}

}  // namespace semiactive::observer
