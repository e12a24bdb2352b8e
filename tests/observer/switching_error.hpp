#pragma once
/// The switching test of the observer's robustness to the damping, shared by the robust and the
/// scheduled gains' tests.
#include <cmath>
#include <random>

#include "observer_fixtures.hpp"
#include "semiactive/observer/design_analysis.hpp"
#include "semiactive/observer/extended_observer.hpp"
#include "semiactive/observer/gain_schedule.hpp"

namespace semiactive::testing {

/// The linear LPV plant xa+ = A(c) xa, y = C(c) xa whose damping switches at random between c_min and
/// c_max at every step (each corner independently, seeded), the observer given the applied damping; the
/// scaled estimation error after `steps` over the initial one (no noise, wrong initial state).
inline double switching_error_ratio(const observer::ObserverGain& gain, int steps, unsigned seed) {
  const model::FullCarModel& car = sedan();
  observer::ExtendedObserver obs(car, gain);
  const observer::AugmentedModel& m = obs.model();
  const observer::DampingBox box = observer::damping_box(car);
  std::mt19937 rng(seed);
  std::bernoulli_distribution high(0.5);
  observer::AugmentedVector xa = observer::AugmentedVector::Zero();
  xa(0) = 0.01;
  xa(1) = -0.004;
  xa(2) = 0.003;
  xa(8) = 0.05;
  xa(10) = 0.3;  // a wheel rate: the deflection rate the observer misjudges
  xa.tail<4>() << 0.02, 0.01, -0.01, 0.015;
  obs.reset(model::StateVector::Zero(), model::CornerVector::Zero());  // wrong: all zero
  const double e0 = (obs.augmented_state() - xa).cwiseQuotient(gain.state_scale).norm();
  double e = e0;
  model::CornerVector c = box.c_nom;  // in force during the step that ends at the first sample
  for (int k = 0; k < steps; ++k) {
    const observer::DampingVertex at = observer::damping_model(m, car, c);
    obs.update(at.C * xa, c);  // sampled with the damping c in force
    e = (obs.augmented_state() - xa).cwiseQuotient(gain.state_scale).norm();
    if (!std::isfinite(e) || e > 1e6 * e0) return std::isfinite(e) ? e / e0 : 1e300;
    for (int i = 0; i < 4; ++i) c(i) = high(rng) ? box.c_max : box.c_min;  // the next command
    xa = observer::damping_model(m, car, c).A * xa;
  }
  return e / e0;
}

}  // namespace semiactive::testing
