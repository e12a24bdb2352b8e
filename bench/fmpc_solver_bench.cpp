/// FMPC solver benchmarks: badly scaled suspension-like QPs (inputs ~1e3 N, states ~1e-2 m), box bounds
/// on u, warm started as in closed loop.
///
/// The closed loop: the plant x+ = A x + B u0 + w (w: random accelerations on the velocity states, a road)
/// is simulated once at set-up under the converged MPC (accurate mode, tolerance 1e-10), which gives a
/// sequence of initial states and their optimal objectives. The timed solver then solves that sequence in
/// order, each problem warm started from its own previous solution shifted by one stage, exactly as a
/// controller does. The input ranges contain zero as a semi-active force range does (u in [-500, 1500] N
/// on half of the inputs, [-1500, 1500] N on the others); about 9 % of the input bounds are active.
///
/// The *Scheduled variants scale every B_k by a factor that changes every period (1 + 0.2 sin(0.05 i)), as
/// the LPV MPC's damping-rate scheduling does: the solver then rescales B and re-forms the condensed pairs at
/// every solve, which the fixed-model variants skip.
///
/// BM_FmpcCorpusAccurate: accurate mode, cold start, on the first kCorpusProblems problems of the generated
/// corpus (tests/solver/ocp_qp_corpus.hpp: N 1..100, nx 1..20, nu 1..6, bad units, rounding-level entries,
/// some infeasible); each problem solved three times, its time the fastest; counters median_us and worst_us
/// over the problems (median_box_us, median_general_us: of those without and with general rows), solved =
/// fraction with status solved.
///
/// Counters: newton = iterations per solve; excess = mean of (f - f*) / |f*| over the solves (f: the
/// objective of the returned trajectory, f*: the converged optimum; negative when a real-time solve returns
/// an iterate whose dynamics do not yet hold), excess_max its largest value; p50_us, p99_us: percentiles of
/// the single solve times (the Time column is their mean). The *Fixed variants run the
/// first 100 problems of the sequence (the same start points whatever the speed), for instruction counts
/// under valgrind --tool=callgrind.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "../tests/solver/ocp_qp_corpus.hpp"
#include "../tests/solver/random_ocp_qp.hpp"  // the same badly scaled problem the tests solve
#include "semiactive/solver/fmpc_solver.hpp"

namespace {

using namespace semiactive::solver;

constexpr int kClosedLoopSteps = 400;
constexpr double kRoadAcceleration = 5e-2;  // std of the velocity change per period not predicted [m/s]

/// The suspension-like problem with semi-active-like input ranges, and a closed-loop sequence for it.
struct ClosedLoop {
  OcpQp qp;
  std::vector<Eigen::VectorXd> x0;
  std::vector<double> optimum;
  OcpQpSolution before_first;  // converged solution of the problem before the first one (warm start of x0[0])

  std::vector<Eigen::MatrixXd> B;  // B of each problem of the sequence

  ClosedLoop(const QpDimensions& d, bool scheduled)
      : qp(semiactive::solver::testing::suspension_like_qp(d, 1)), before_first(d) {
    const Eigen::MatrixXd B0 = qp.B[0];
    for (Eigen::Index k = 0; k < d.N; ++k)
      for (Eigen::Index j = 0; j < d.nu; j += 2) qp.lbu[k][j] = -500.0;
    FmpcSolver reference(d, FmpcSettings::accurate(1e-10));
    std::mt19937 g(2);
    std::normal_distribution<double> n(0.0, 1.0);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(d.nx);
    // Run in for 50 periods so that the sequence starts in a stationary closed loop.
    for (int i = -50; i < kClosedLoopSteps; ++i) {
      const Eigen::MatrixXd Bi = scheduled ? Eigen::MatrixXd((1.0 + 0.2 * std::sin(0.05 * i)) * B0) : B0;
      for (auto& b : qp.B) b = Bi;
      qp.x0 = x;
      reference.solve(qp);
      if (i >= 0) {
        x0.push_back(x);
        B.push_back(Bi);
        optimum.push_back(objective(qp, reference.solution()));
      } else if (i == -1) {
        before_first = reference.solution();
      }
      x = qp.A[0] * x + qp.B[0] * reference.solution().u[0];
      for (Eigen::Index j = 1; j < d.nx; j += 2) x[j] += kRoadAcceleration * n(g);
    }
  }
};

void run(benchmark::State& state, FmpcSettings settings, bool scheduled = false) {
  const QpDimensions d{state.range(0), state.range(1), 4};
  ClosedLoop loop(d, scheduled);
  OcpQp& qp = loop.qp;
  FmpcSolver solver(d, settings);
  OcpQpSolution warm = loop.before_first;
  double newton = 0.0, solves = 0.0, failures = 0.0, excess = 0.0, excess_max = -1e300;
  std::size_t i = 0;
  std::vector<double> times_us;
  times_us.reserve(1 << 16);
  // What changes between the problems of the sequence: x0, and B when scheduled (the caller says so).
  MatrixChanges changed = MatrixChanges::none();
  changed.B = scheduled;
  for (auto _ : state) {
    if (i == loop.x0.size()) {
      i = 0;
      warm = loop.before_first;
    }
    qp.x0 = loop.x0[i];
    if (scheduled)
      for (auto& b : qp.B) b = loop.B[i];  // same size: no allocation
    warm.shift();
    // Manual timing of the solve alone: pausing the benchmark's timers reads the process CPU clock, a
    // system call on this VM that would add a few microseconds to every solve.
    const auto start = std::chrono::steady_clock::now();
    const FmpcInfo info = solver.solve(qp, warm, changed);
    benchmark::DoNotOptimize(info);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    state.SetIterationTime(seconds);
    times_us.push_back(1e6 * seconds);
    warm = solver.solution();
    const double e = (info.objective - loop.optimum[i]) / std::abs(loop.optimum[i]);
    excess += e;
    excess_max = std::max(excess_max, e);
    newton += info.iterations;
    solves += 1;
    failures += info.status == SolverStatus::numerical_failure ? 1.0 : 0.0;
    ++i;
  }
  // Percentiles of the single solves (the Time column is their mean).
  std::sort(times_us.begin(), times_us.end());
  auto percentile = [&times_us](double p) {
    return times_us[std::min(times_us.size() - 1,
                             static_cast<std::size_t>(p * static_cast<double>(times_us.size())))];
  };
  state.counters["p50_us"] = percentile(0.5);
  state.counters["p99_us"] = percentile(0.99);
  state.counters["newton"] = newton / solves;
  state.counters["excess"] = excess / solves;
  state.counters["excess_max"] = excess_max;
  state.counters["failures"] = failures;
}

void BM_FmpcRealTime(benchmark::State& state) {
  run(state, FmpcSettings::real_time());
}
void BM_FmpcAccurate(benchmark::State& state) {
  run(state, FmpcSettings::accurate(1e-8));
}

void BM_FmpcRealTimeScheduled(benchmark::State& state) {
  run(state, FmpcSettings::real_time(), true);
}
void BM_FmpcAccurateScheduled(benchmark::State& state) {
  run(state, FmpcSettings::accurate(1e-8), true);
}

constexpr unsigned kCorpusProblems = 300;
constexpr int kCorpusRepeats = 3;

void BM_FmpcCorpusAccurate(benchmark::State& state) {
  std::vector<semiactive::solver::testing::CorpusProblem> problems;
  std::vector<FmpcSolver> solvers;
  for (unsigned i = 0; i < kCorpusProblems; ++i) {
    problems.push_back(semiactive::solver::testing::corpus_problem(i));
    solvers.emplace_back(problems.back().qp.dims, FmpcSettings::accurate());
  }
  std::vector<double> fastest(kCorpusProblems, 1e300);
  std::vector<double> box, general;  // fastest times of the problems without and with general rows
  double solved = 0.0;
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t p = i % kCorpusProblems;
    const auto start = std::chrono::steady_clock::now();
    // A repeat solves the same problem again: the caller says nothing changed (as the solver found out by
    // itself when it compared copies), so the fastest of the repeats is the solve without set-up.
    const FmpcInfo info =
        solvers[p].solve(problems[p].qp, i < kCorpusProblems ? MatrixChanges::all() : MatrixChanges::none());
    benchmark::DoNotOptimize(info);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    state.SetIterationTime(seconds);
    fastest[p] = std::min(fastest[p], 1e6 * seconds);
    if (i < kCorpusProblems) solved += info.status == SolverStatus::solved ? 1.0 : 0.0;
    ++i;
  }
  for (unsigned p = 0; p < kCorpusProblems; ++p) (problems[p].general ? general : box).push_back(fastest[p]);
  auto median = [](std::vector<double>& v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[v.size() / 2];
  };
  state.counters["median_box_us"] = median(box);
  state.counters["median_general_us"] = median(general);
  std::sort(fastest.begin(), fastest.end());
  state.counters["median_us"] = fastest[fastest.size() / 2];
  state.counters["worst_us"] = fastest.back();
  state.counters["solved"] = solved / kCorpusProblems;
}

void sizes(benchmark::internal::Benchmark* b) {
  for (int nx : {14, 18}) b->Args({10, nx});
  for (int N : {5, 20, 40, 80}) b->Args({N, 14});  // N scaling
}

/// The two N = 10 problems of the targets.
void nominal_sizes(benchmark::internal::Benchmark* b) {
  for (int nx : {14, 18}) b->Args({10, nx});
}
/// Microseconds, the solve's own time, five repetitions reported as aggregates.
void timed(benchmark::internal::Benchmark* b) {
  b->Unit(benchmark::kMicrosecond)->UseManualTime()->Repetitions(5)->ReportAggregatesOnly(true);
}

BENCHMARK(BM_FmpcRealTime)->Apply(sizes)->Apply(timed);
BENCHMARK(BM_FmpcAccurate)->Apply(sizes)->Apply(timed);
BENCHMARK(BM_FmpcRealTimeScheduled)->Apply(nominal_sizes)->Apply(timed);
BENCHMARK(BM_FmpcAccurateScheduled)->Apply(nominal_sizes)->Apply(timed);

BENCHMARK(BM_FmpcCorpusAccurate)
    ->Unit(benchmark::kMicrosecond)
    ->UseManualTime()
    ->Iterations(kCorpusProblems* kCorpusRepeats);

// The same benchmarks on the fixed first 100 problems (callgrind), under their own names.
BENCHMARK(BM_FmpcRealTime)
    ->Name("BM_FmpcRealTimeFixed")
    ->Args({10, 14})
    ->Args({10, 18})
    ->Unit(benchmark::kMicrosecond)
    ->UseManualTime()
    ->Iterations(100);
BENCHMARK(BM_FmpcAccurate)
    ->Name("BM_FmpcAccurateFixed")
    ->Args({10, 14})
    ->Args({10, 18})
    ->Unit(benchmark::kMicrosecond)
    ->UseManualTime()
    ->Iterations(100);

}  // namespace
