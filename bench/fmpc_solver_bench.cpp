/// FMPC solver benchmarks: badly scaled suspension-like QPs (inputs ~1e3 N, states ~1e-2 m), box bounds
/// on u, warm started as in closed loop (the previous solution shifted by one stage, x0 moved along it).
/// Counters: newton = iterations per solve. The *Fixed variants run a fixed sequence of 100 solves (same
/// start points whatever the speed), for instruction counts under valgrind --tool=callgrind.
#include <cmath>
#include <random>

#include <benchmark/benchmark.h>

#include "../tests/solver/random_ocp_qp.hpp"  // the same badly scaled problem the tests solve
#include "semiactive/solver/fmpc_solver.hpp"

namespace {

using namespace semiactive::solver;

void run(benchmark::State& state, FmpcSettings settings) {
  const QpDimensions d{state.range(0), state.range(1), 4};
  OcpQp qp = semiactive::solver::testing::suspension_like_qp(d, 1);
  FmpcSolver solver(d, settings);
  solver.solve(qp);
  OcpQpSolution warm = solver.solution();
  // A pool of closed-loop-like start points: x0 along the previous prediction, plus a disturbance.
  std::mt19937 g(2);
  std::normal_distribution<double> n(0.0, 1.0);
  double newton = 0.0, solves = 0.0, failures = 0.0;
  Eigen::VectorXd disturbance(d.nx);
  for (auto _ : state) {
    state.PauseTiming();
    warm = solver.solution();
    for (Eigen::Index i = 0; i < d.nx; ++i) disturbance[i] = 2e-3 * n(g);
    qp.x0 = warm.x[1] + disturbance;
    if (qp.x0.lpNorm<Eigen::Infinity>() < 5e-3 || qp.x0.lpNorm<Eigen::Infinity>() > 0.1)
      qp.x0 = 0.02 * disturbance / 2e-3;
    warm.shift();
    state.ResumeTiming();
    const FmpcInfo info = solver.solve(qp, warm);
    benchmark::DoNotOptimize(info);
    newton += info.iterations;
    solves += 1;
    failures += info.status == SolverStatus::NumericalFailure ? 1.0 : 0.0;
  }
  state.counters["newton"] = newton / solves;
  state.counters["failures"] = failures;
}

void BM_FmpcRealTime(benchmark::State& state) {
  run(state, FmpcSettings::real_time());
}
void BM_FmpcAccurate(benchmark::State& state) {
  run(state, FmpcSettings::accurate(1e-8));
}

void sizes(benchmark::internal::Benchmark* b) {
  for (int nx : {14, 18}) b->Args({10, nx});
  for (int N : {5, 20, 40, 80}) b->Args({N, 14});
}

BENCHMARK(BM_FmpcRealTime)
    ->Apply(sizes)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_FmpcAccurate)
    ->Apply(sizes)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

void BM_FmpcRealTimeFixed(benchmark::State& state) {
  run(state, FmpcSettings::real_time());
}
void BM_FmpcAccurateFixed(benchmark::State& state) {
  run(state, FmpcSettings::accurate(1e-8));
}
BENCHMARK(BM_FmpcRealTimeFixed)
    ->Args({10, 14})
    ->Args({10, 18})
    ->Unit(benchmark::kMicrosecond)
    ->Iterations(100);
BENCHMARK(BM_FmpcAccurateFixed)
    ->Args({10, 14})
    ->Args({10, 18})
    ->Unit(benchmark::kMicrosecond)
    ->Iterations(100);

}  // namespace
