#pragma once
/// The extended H2 observer in the loop: the controller sees its estimate of the state and the road.
#include "semiactive/observer/extended_observer.hpp"
#include "semiactive/sim/scenario.hpp"
#include "semiactive/sim/state_estimator.hpp"

namespace semiactive::sim {

class ObserverEstimator final : public StateEstimator {
 public:
  ObserverEstimator(const model::FullCarModel& car, const observer::ObserverGain& gain)
      : observer_(car, gain) {}
  void reset(const model::StateVector& x0, const model::CornerVector& w0) override {
    observer_.reset(x0, w0);
  }
  void update(const model::MeasurementVector& y, const model::CornerVector& damping_applied,
              const plant::FullCarPlant&) noexcept override {
    observer_.update(y, damping_applied);  // the truth is not used
  }
  const model::StateVector& state() const noexcept override { return observer_.state(); }
  const model::CornerVector& road() const noexcept override { return observer_.road(); }
  bool last_update_ok() const noexcept override { return observer_.last_update_ok(); }

 private:
  observer::ExtendedObserver observer_;
};

/// The observer gain a scenario asks for: its gain file when given; else a gain shipped in
/// data/observers/ made with exactly the scenario's [observer] settings and sensor noise for this car;
/// else designed now (once per process and settings: about a second for the default nominal design,
/// minutes of CSDP for the scheduled option).
observer::ObserverGain scenario_observer_gain(const Scenario& scenario, const model::FullCarModel& car);

}  // namespace semiactive::sim
