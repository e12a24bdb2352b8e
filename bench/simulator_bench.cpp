// Closed-loop simulator speed: a 60 s passive drive on the ISO 8608 class C road at 50 km/h,
// plant integrated by RK4 at 1 kHz, controller at 5 ms, logging of both logs (per period and per plant step)
// included (CSV writing excluded).
#include <benchmark/benchmark.h>

#include "semiactive/io/vehicle_file.hpp"
#include "semiactive/sim/closed_loop.hpp"

namespace {

void BM_PassiveDriveIsoC60s(benchmark::State& state) {
  const semiactive::sim::Scenario scenario =
      semiactive::sim::load_scenario(semiactive::io::data_directory() / "scenarios" / "iso-c-50kmh.toml");
  for (auto _ : state) {
    const auto log = semiactive::sim::run_closed_loop(scenario, "passive");
    benchmark::DoNotOptimize(log.plant.rows());
  }
  state.counters["simulated_s"] = scenario.duration_s;
  state.counters["real_time_factor"] = benchmark::Counter(
      scenario.duration_s * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PassiveDriveIsoC60s)->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace
