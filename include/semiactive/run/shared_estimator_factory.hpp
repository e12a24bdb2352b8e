#pragma once
/// An estimator factory for many runs of the same scenarios: the extended H2 observer's gain (an LMI
/// design of a few seconds) is designed once per scenario and shared by every controller run on it.
/// Safe to call from several threads (the designs are serialised: CSDP need not be re-entrant).
#include "semiactive/sim/closed_loop.hpp"

namespace semiactive::run {

/// The estimator the scenario asks for: the true state, the Kalman filter, or the extended observer with
/// the gain designed the first time that scenario (file, name, vehicle, Ts and measurement set) asks for
/// one. The observer's own settings are the file's: a run whose [observer] table was changed after reading
/// needs a factory of its own.
sim::EstimatorFactory shared_estimator_factory();

}  // namespace semiactive::run
