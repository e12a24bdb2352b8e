#include "semiactive/run/shared_estimator_factory.hpp"

#include <map>
#include <memory>
#include <mutex>

#include "semiactive/io/vehicle_json.hpp"
#include "semiactive/sim/observer_estimator.hpp"
#include "semiactive/sim/true_state_estimator.hpp"

namespace semiactive::run {

sim::EstimatorFactory shared_estimator_factory() {
  struct Cache {
    std::mutex mutex;
    std::map<std::string, observer::ObserverGain> gains;
  };
  auto cache = std::make_shared<Cache>();
  return [cache](const sim::Scenario& s,
                 const model::FullCarModel& car) -> std::unique_ptr<observer::StateEstimator> {
    if (s.estimation == sim::Estimation::true_state) return std::make_unique<sim::TrueStateEstimator>();
    const std::lock_guard lock(cache->mutex);
    if (s.observer == sim::ObserverKind::kalman) return sim::make_state_estimator(s, car);  // no design
    // The gain depends on the car, the period and the sensors: a scenario changed after reading (overrides)
    // gets its own design.
    const std::string key = s.file.string() + "|" + s.name + "|" + io::vehicle_to_json(s.vehicle).dump() +
                            "|" + std::to_string(s.ts) + "|" + std::string(model::to_string(s.sensors.set));
    auto it = cache->gains.find(key);
    if (it == cache->gains.end()) it = cache->gains.emplace(key, sim::scenario_observer_gain(s, car)).first;
    return std::make_unique<observer::ObserverEstimator>(car, it->second);
  };
}

}  // namespace semiactive::run
