// The clairvoyant limit's speed on the shipped class C road at 50 km/h (ideal damper, 10 ms valve): one SCP
// iteration (linearise all periods, one LQ problem by FMPC, one simulation) and a whole SCP from passive, for
// each comfort weighting (0 flat, 1 W_k) and run length (periods of 5 ms).
#include <benchmark/benchmark.h>

#include <map>
#include <memory>

#include "semiactive/io/vehicle_file.hpp"
#include "semiactive/limit/scenario_limit.hpp"

namespace {

using semiactive::limit::ComfortWeighting;

const semiactive::limit::ScenarioLimitProblem& problem(double duration) {
  static std::map<double, std::unique_ptr<semiactive::limit::ScenarioLimitProblem>> problems;
  auto& p = problems[duration];
  if (!p) {
    semiactive::sim::Scenario s =
        semiactive::sim::load_scenario(semiactive::io::data_directory() / "scenarios" / "iso-c-50kmh.toml");
    s.duration_s = duration;
    semiactive::limit::ScenarioLimitSettings settings;
    settings.start_laws = {"skyhook"};
    p = std::make_unique<semiactive::limit::ScenarioLimitProblem>(s, settings);
  }
  return *p;
}

void run(benchmark::State& state, int max_iterations) {
  const double duration = static_cast<double>(state.range(1)) * 0.005;
  const semiactive::limit::ScenarioLimitProblem& p = problem(duration);
  semiactive::limit::LimitSettings settings;
  settings.comfort_weighting = state.range(0) == 0 ? ComfortWeighting::flat : ComfortWeighting::wk;
  settings.tyre_load_weight = 3.0;
  settings.max_iterations = max_iterations;
  const std::vector<semiactive::model::CornerVector> passive(static_cast<std::size_t>(state.range(1)),
                                                             p.plant().bounds().nominal);
  semiactive::limit::LimitInfo info;
  for (auto _ : state) {
    const semiactive::limit::LimitResult r = improve(p.plant(), passive, settings);
    info = r.info;
    benchmark::DoNotOptimize(r.info.cost);
  }
  state.counters["lq_problems"] = info.iterations;
  state.counters["fmpc_iterations"] = static_cast<double>(info.qp_iterations);
  state.counters["improvement"] = 1.0 - info.cost / info.initial_cost;
  state.counters["lq_share"] = info.seconds_lq / info.seconds;
  state.counters["linearise_share"] = info.seconds_linearise / info.seconds;
}

void BM_LimitScpIteration(benchmark::State& state) {
  run(state, 1);
}
BENCHMARK(BM_LimitScpIteration)
    ->ArgsProduct({{0, 1}, {400, 2000}})
    ->ArgNames({"wk", "periods"})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);

void BM_LimitScp(benchmark::State& state) {
  run(state, semiactive::limit::LimitSettings{}.max_iterations);
}
BENCHMARK(BM_LimitScp)
    ->ArgsProduct({{0, 1}, {400}})
    ->ArgNames({"wk", "periods"})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace
