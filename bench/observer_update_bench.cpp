// The online observer step (predict + correct, 18 states, 8 measurements) as the control loop calls it.
#include <benchmark/benchmark.h>

#include "semiactive/io/vehicle_file.hpp"
#include "semiactive/observer/extended_observer.hpp"
#include "semiactive/observer/observer_design.hpp"

namespace {

void observer_update(benchmark::State& state, semiactive::model::MeasurementSet set) {
  using namespace semiactive;
  const model::FullCarModel car(io::load_vehicle(io::data_directory() / "vehicles" / "sedan.toml"));
  observer::DesignSettings settings;
  settings.lambda = observer::default_lambda(set);
  settings.method = observer::DesignMethod::riccati;  // the gain's origin does not matter for the step
  const observer::ObserverGain gain =
      observer::design_observer(car, model::kDefaultSamplingPeriod, set, settings);
  observer::ExtendedObserver obs(car, gain);
  obs.reset(model::StateVector::Zero(), model::CornerVector::Zero());
  model::MeasurementVector y = model::MeasurementVector::Constant(1e-3);
  const model::CornerVector c = model::CornerVector::Constant(2000.0);
  int k = 0;
  for (auto _ : state) {
    y(k++ % 8) += 1e-6;
    obs.update(y, c);
    benchmark::DoNotOptimize(obs.state().data());
  }
}

BENCHMARK_CAPTURE(observer_update, slides, semiactive::model::MeasurementSet::slides);
BENCHMARK_CAPTURE(observer_update, production, semiactive::model::MeasurementSet::production);

}  // namespace
