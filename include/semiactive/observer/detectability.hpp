#pragma once
/// Detectability of the augmented pair (A_obs, C_obs) with respect to a pole-placement disk: the PBH
/// test rank [z I - A_obs; C_obs] = 18 at every eigenvalue z of A_obs outside the disk of centre mu
/// and radius varrho, and at every eigenvalue with |z| >= 1. A mode that fails cannot be moved by any
/// gain L, so no observer with its poles in the disk exists.
#include <complex>
#include <string>
#include <vector>

#include "semiactive/observer/augmented_model.hpp"

namespace semiactive::observer {

/// One eigenvalue of A_obs that the measurements cannot see.
struct UnobservableMode {
  std::complex<double> eigenvalue;   ///< z
  int multiplicity = 1;              ///< dimension of the unobservable subspace at z
  double smallest_singular_value{};  ///< of [z I - A_obs; C_obs] in scaled coordinates
  std::vector<std::string> states;   ///< states with a significant share of the unobservable vectors
};

struct DetectabilityReport {
  bool detectable = true;
  std::vector<UnobservableMode> modes;  ///< empty when detectable
  /// Smallest PBH singular value (scaled coordinates) over the tested eigenvalues: how far the
  /// configuration is from losing detectability (0 when it has).
  double margin = 0.0;
  int tested_eigenvalues = 0;
  /// One readable paragraph: the verdict and, when not detectable, each mode and its states.
  std::string message;
};

/// `state_scale` (18, state units) and `output_scale` (8, measurement units) put the PBH matrix in
/// comparable units; the tolerance is relative to its largest singular value.
DetectabilityReport check_detectability(const AugmentedModel& model, double mu, double radius,
                                        const AugmentedVector& state_scale, const OutputVector& output_scale,
                                        double tolerance = 1e-7);

}  // namespace semiactive::observer
