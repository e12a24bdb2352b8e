// The online observer step (predict + correct, 18 states, 8 measurements) as the control loop calls it,
// with the shipped gains: the default nominal gain (one filter gain) and the gain-scheduled option
// (five filter gains M_0 + sum_j theta_j M_j, weighted by the damping command at every step); and the
// time-varying Kalman filter (covariance propagated at the applied damping and Joseph update every step).
#include <benchmark/benchmark.h>

#include <string>

#include "semiactive/io/vehicle_file.hpp"
#include "semiactive/observer/extended_observer.hpp"
#include "semiactive/observer/kalman_observer.hpp"
#include "semiactive/observer_design/gain_file.hpp"

namespace {

/// Times obs.update(y, c) with a measurement and a command that change every step, the command away from
/// c_nom at every corner (a scheduled gain then uses all five filter gains; the Kalman filter's work does
/// not depend on it, its numbers do).
template <class Observer>
void time_updates(benchmark::State& state, const semiactive::model::FullCarModel& car, Observer& obs) {
  using namespace semiactive;
  obs.reset(model::StateVector::Zero(), model::CornerVector::Zero());
  model::MeasurementVector y = model::MeasurementVector::Constant(1e-3);
  const double c_min = car.parameters().damper.c_min, c_max = car.parameters().damper.c_max;
  model::CornerVector c(c_min, c_max, 0.3 * c_min + 0.7 * c_max, 0.8 * c_min + 0.2 * c_max);
  int k = 0;
  for (auto _ : state) {
    y(k % 8) += 1e-6;
    c(k % 4) = (k & 4) != 0 ? c_max : c_min;
    ++k;
    obs.update(y, c);
    benchmark::DoNotOptimize(obs.state().data());
  }
}

void observer_update(benchmark::State& state, const std::string& gain_file) {
  using namespace semiactive;
  const model::FullCarModel car(io::load_vehicle(io::data_directory() / "vehicles" / "sedan.toml"));
  observer::ExtendedObserver obs(car,
                                 observer_design::load_gain(io::data_directory() / "observers" / gain_file));
  time_updates(state, car, obs);
  state.counters["gains"] = obs.gain_count();
}

void kalman_update(benchmark::State& state, semiactive::model::MeasurementSet set, double lambda,
                   bool er_damper = false) {
  using namespace semiactive;
  const model::FullCarModel car(io::load_vehicle(io::data_directory() / "vehicles" / "sedan.toml"));
  observer::KalmanSettings settings;
  settings.lambda = lambda;
  // The filter that models the ER damper's force law (its secant damping at the estimate).
  if (er_damper) settings.er_damper = model::ErDamperLaw{};
  observer::KalmanObserver kf(car, model::kDefaultSamplingPeriod, set, settings);
  time_updates(state, car, kf);
}

BENCHMARK_CAPTURE(observer_update, slides_nominal, std::string("sedan_slides_lambda1.json"));
BENCHMARK_CAPTURE(observer_update, production_nominal, std::string("sedan_production_lambda098.json"));
BENCHMARK_CAPTURE(observer_update, slides_scheduled, std::string("sedan_slides_lambda1_scheduled.json"));
BENCHMARK_CAPTURE(observer_update, production_scheduled,
                  std::string("sedan_production_lambda098_scheduled.json"));
BENCHMARK_CAPTURE(kalman_update, slides_kalman, semiactive::model::MeasurementSet::slides, 1.0);
BENCHMARK_CAPTURE(kalman_update, production_kalman, semiactive::model::MeasurementSet::production, 0.98);
BENCHMARK_CAPTURE(kalman_update, slides_kalman_er, semiactive::model::MeasurementSet::slides, 1.0, true);

}  // namespace
