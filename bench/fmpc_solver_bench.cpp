/// FMPC solver benchmarks: badly scaled suspension-like QPs (inputs ~1e3 N, states ~1e-2 m), box bounds
/// on u, warm started as in closed loop (the previous solution shifted by one stage, x0 moved along it).
/// Counters: newton = iterations per solve.
#include <cmath>
#include <random>

#include <benchmark/benchmark.h>

#include "semiactive/solver/fmpc_solver.hpp"

namespace {

using namespace semiactive::solver;

Eigen::MatrixXd gaussian(std::mt19937& g, Eigen::Index r, Eigen::Index c) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::MatrixXd m(r, c);
  for (Eigen::Index j = 0; j < c; ++j)
    for (Eigen::Index i = 0; i < r; ++i) m(i, j) = n(g);
  return m;
}

/// Chain of lightly damped oscillators (1-13 Hz), Ts = 5 ms; forces of order 1e3 N, states 1e-2 m.
OcpQp suspension_like(const QpDimensions& d, unsigned seed) {
  std::mt19937 g(seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  OcpQp qp(d);
  const double ts = 0.005;
  Eigen::MatrixXd Ac = Eigen::MatrixXd::Zero(d.nx, d.nx);
  for (Eigen::Index i = 0; i + 1 < d.nx; i += 2) {
    const double w = 2 * M_PI * (1.0 + 12.0 * uni(g)), zeta = 0.05 + 0.3 * uni(g);
    Ac(i, i + 1) = 1.0;
    Ac(i + 1, i) = -w * w;
    Ac(i + 1, i + 1) = -2 * zeta * w;
    if (i + 2 < d.nx) Ac(i + 1, i + 2) = 0.3 * w * w * uni(g);
  }
  const Eigen::MatrixXd Bc = 1e-3 * gaussian(g, d.nx, d.nu);
  Eigen::MatrixXd A = Eigen::MatrixXd::Identity(d.nx, d.nx), B = Eigen::MatrixXd::Zero(d.nx, d.nu);
  const Eigen::MatrixXd step = Eigen::MatrixXd::Identity(d.nx, d.nx) + ts / 20 * Ac;
  for (int s = 0; s < 20; ++s) {
    B = step * B + ts / 20 * Bc;
    A = step * A;
  }
  const Eigen::MatrixXd C = gaussian(g, d.nx, d.nx);
  const Eigen::MatrixXd Q = 1e4 * C.transpose() * C / static_cast<double>(d.nx);
  for (Eigen::Index k = 0; k < d.N; ++k) {
    qp.A[k] = A;
    qp.B[k] = B;
    qp.Q[k] = Q;
    qp.R[k] = 1e-6 * Eigen::MatrixXd::Identity(d.nu, d.nu);
    qp.lbu[k].setConstant(-1500.0);
    qp.ubu[k].setConstant(1500.0);
    for (Eigen::Index j = 0; j < d.nu; j += 2) qp.lbu[k][j] = 200.0;
  }
  qp.Q[d.N] = 10.0 * Q;
  qp.x0 = 0.02 * gaussian(g, d.nx, 1);
  return qp;
}

void run(benchmark::State& state, FmpcSettings settings) {
  const QpDimensions d{state.range(0), state.range(1), 4};
  OcpQp qp = suspension_like(d, 1);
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

}  // namespace
