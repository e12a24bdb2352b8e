/// One whole control step of the MPC laws (scheduling, QP build, solve, command) over the states of a
/// realistic trajectory: the slides' scenario (frontal then lateral bump, 20 m/s, 7 s), or the study's
/// class C road at 50 km/h (10 s: the car excited at every step), driven through the discrete linear model
/// in closed loop with lpv-mpc itself (the true force c z_def_dot applied), so the warm starts see what
/// they see in a simulation. Each step is timed with steady_clock;
/// counters: median_us, p99_us, p999_us, max_us (wall clock), cpu_median_us, cpu_p999_us, cpu_max_us
/// (thread CPU time, which excludes preemption by other processes on a shared machine), newton (mean
/// iterations per step), fallbacks; with at least two passes over the trajectory, denoised_median_us,
/// denoised_p999_us, denoised_max_us: percentiles over the steps of each step's fastest pass.
///
///   build-mpc/bench/lpv_mpc_step_bench --benchmark_repetitions=1
#include <algorithm>
#include <chrono>
#include <ctime>
#include <vector>

#include <benchmark/benchmark.h>
#include <toml++/toml.h>

#include "semiactive/catalogue/controller_factory.hpp"
#include "semiactive/io/toml_table.hpp"
#include "semiactive/io/vehicle_file.hpp"
#include "semiactive/road/road_segment.hpp"
#include "semiactive/road/slides_scenario.hpp"
#include "semiactive/road/wheel_road.hpp"

namespace {

using namespace semiactive;

struct Trajectory {
  std::vector<model::StateVector> x;
  std::vector<model::CornerVector> w;
  double speed_mps = 0.0;  // laws with the wheelbase preview read it
};

struct Setup {
  model::FullCarModel car{io::load_vehicle(io::data_directory() / "vehicles" / "sedan.toml")};
  model::DiscreteModel discrete = model::discretise(car, model::kDefaultSamplingPeriod);
  realtime_catalogue::ControllerContext context{&car,
                                                &discrete};  // the C interface's: the vehicle's valve lag
  realtime_catalogue::ControllerContext er_context =
      with_er_damper(context);  // the study's plant: the ER damper
  Trajectory slides;            // the slides' bumps: a level road but for two bumps
  Trajectory iso_c;             // the study's class C road at 50 km/h, 10 s: the car excited at every step

  static realtime_catalogue::ControllerContext with_er_damper(realtime_catalogue::ControllerContext c) {
    c.damper = control::damper_prediction("er", c.car->parameters(), model::ErDamperLaw{});
    return c;
  }

  /// The car driven over `profile` in closed loop with lpv-mpc (the true force c z_def_dot applied).
  Trajectory drive(road::RoadProfilePtr profile, double speed_mps, double front_axle_start_m,
                   double duration_s) {
    const road::WheelRoad wheels(std::move(profile), speed_mps, car.parameters().wheelbase(),
                                 front_axle_start_m);
    auto law = catalogue::make_controller("lpv-mpc", context);
    const int steps = static_cast<int>(duration_s / discrete.ts);
    Trajectory t;
    t.speed_mps = speed_mps;
    model::StateVector x = model::StateVector::Zero();
    const model::CornerValues cn = car.parameters().nominal_damping();
    const model::CornerVector nominal(cn[0], cn[1], cn[2], cn[3]);
    for (int k = 0; k < steps; ++k) {
      const model::CornerValues h = wheels.heights(k * discrete.ts);
      const model::CornerVector w(h[0], h[1], h[2], h[3]);
      t.x.push_back(x);
      t.w.push_back(w);
      const model::MeasurementVector y = model::MeasurementVector::Zero();
      const control::ControllerInput in{k * discrete.ts, &y, &x, &w, speed_mps};
      const control::DampingCommand c = law->compute(in);
      const model::CornerVector u = (c.damping - nominal).cwiseProduct(car.deflection_rate(x));
      x = discrete.Ad * x + discrete.B1d * w + discrete.B2d * u;
    }
    return t;
  }

  Setup() {
    const road::SlidesScenarioRoad scenario = road::slides_scenario_road();
    slides = drive(road::make_road_profile(scenario.segments), scenario.speed_mps,
                   scenario.front_axle_start_m, scenario.duration_s);
    road::IsoSegment iso;  // as data/study/iso-c-50kmh.toml
    iso.length_m = 400.0;
    iso.road_class = road::RoadClass::C;
    iso.seed = 8608;
    iso_c = drive(road::make_road_profile({iso}), 50.0 / 3.6, car.parameters().wheelbase(), 10.0);
  }
};

const Setup& setup() {
  static const Setup s;
  return s;
}

/// `settings`: the law's TOML table (as in a scenario's [controllers.<name>]), empty for the defaults;
/// `er`: the car has the ER damper (the study's plant) rather than the ideal one with its valve lag;
/// `iso`: the class C road's trajectory rather than the slides' bumps.
void step_bench(benchmark::State& state, const char* name, const char* settings = "", bool er = false,
                bool iso = false) {
  const Setup& s = setup();
  const Trajectory& trajectory = iso ? s.iso_c : s.slides;
  const toml::table root = toml::parse(settings);
  io::TomlTable table(root, "lpv_mpc_step_bench", std::string("controllers.") + name);
  auto law = catalogue::make_controller(name, er ? s.er_context : s.context, &table);
  const model::MeasurementVector y = model::MeasurementVector::Zero();
  std::vector<double> times;
  times.reserve(1 << 20);
  std::vector<double> cpu;  // thread CPU time: excludes preemption by other processes
  cpu.reserve(1 << 20);
  // Every pass over the trajectory starts from reset(): the same inputs, warm starts and work per step.
  // The minimum over the passes of step k is its time without the machine's noise (interrupts,
  // preemption, cache pollution), so the percentiles of those minima show the algorithm's own tail.
  std::vector<double> best(trajectory.x.size(), 1e300);
  std::size_t k = 0, newton = 0, fallbacks = 0;
  for (auto _ : state) {
    if (k == trajectory.x.size()) {
      k = 0;
      law->reset();
    }
    const control::ControllerInput in{0.0, &y, &trajectory.x[k], &trajectory.w[k], trajectory.speed_mps};
    timespec c0{}, c1{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c0);
    const auto t0 = std::chrono::steady_clock::now();
    const control::DampingCommand c = law->compute(in);
    const auto t1 = std::chrono::steady_clock::now();
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c1);
    if (cpu.size() < cpu.capacity())
      cpu.push_back(1e6 * static_cast<double>(c1.tv_sec - c0.tv_sec) +
                    1e-3 * static_cast<double>(c1.tv_nsec - c0.tv_nsec));
    benchmark::DoNotOptimize(c);
    if (times.size() < times.capacity())
      times.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    best[k] = std::min(best[k], std::chrono::duration<double, std::micro>(t1 - t0).count());
    newton += static_cast<std::size_t>(c.solver_iterations);
    fallbacks += c.fallback ? 1 : 0;
    ++k;
  }
  std::sort(times.begin(), times.end());
  std::sort(cpu.begin(), cpu.end());
  auto at = [](const std::vector<double>& v, double p) {
    return v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size())))];
  };
  auto pct = [&](double p) { return at(times, p); };
  state.counters["cpu_median_us"] = at(cpu, 0.5);
  state.counters["cpu_p999_us"] = at(cpu, 0.999);
  state.counters["cpu_max_us"] = cpu.back();
  state.counters["median_us"] = pct(0.5);
  state.counters["p99_us"] = pct(0.99);
  state.counters["p999_us"] = pct(0.999);
  state.counters["max_us"] = times.back();
  std::sort(best.begin(), best.end());
  if (state.iterations() >= static_cast<benchmark::IterationCount>(2 * best.size())) {
    state.counters["denoised_median_us"] = at(best, 0.5);
    state.counters["denoised_p999_us"] = at(best, 0.999);
    state.counters["denoised_max_us"] = best.back();
  }
  state.counters["newton"] = static_cast<double>(newton) / static_cast<double>(state.iterations());
  state.counters["fallbacks"] = static_cast<double>(fallbacks);
}

}  // namespace

// The default: the "balanced" preset (horizon 60 periods = 0.3 s in 6 input blocks, the schedule along the
// last plan, integrated cost, kappa 1e-4, at most 10 Newton steps) with the wheelbase preview, predicting
// the car's damper: the valve's lag (18 states), and on the ER damper its force law too.
BENCHMARK_CAPTURE(step_bench, lpv_mpc, "lpv-mpc")->Iterations(14000)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(step_bench, lpv_mpc_er, "lpv-mpc", "", true)
    ->Iterations(14000)
    ->Unit(benchmark::kMicrosecond);
// The same on the class C road, the car excited at every step (its rear road changing with the front's).
BENCHMARK_CAPTURE(step_bench, lpv_mpc_er_iso_c, "lpv-mpc", "", true, true)
    ->Iterations(20000)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(step_bench, lpv_mpc_er_frozen_iso_c, "lpv-mpc",
                  "scheduling = \"frozen\"\nhorizon = 40\ninput_blocks = 10\npreview = \"none\"\n", true,
                  true)
    ->Iterations(20000)
    ->Unit(benchmark::kMicrosecond);
// The slides' damper (the command in force at once, 14 states), and the schedule frozen over 40 periods in
// 10 blocks (the former default).
BENCHMARK_CAPTURE(step_bench, lpv_mpc_ideal_damper, "lpv-mpc", "damper_model = \"ideal\"\n")
    ->Iterations(14000)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(step_bench, lpv_mpc_er_frozen, "lpv-mpc",
                  "scheduling = \"frozen\"\nhorizon = 40\ninput_blocks = 10\n", true)
    ->Iterations(14000)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(step_bench, lpv_mpc_er_wk, "lpv-mpc", "comfort_weighting = \"wk\"\n", true)
    ->Iterations(14000)
    ->Unit(benchmark::kMicrosecond);
// The nonlinear MPC on the ER damper: one real-time iteration over N stages of 18 states (docs/mpc.md), at
// its default horizon (80) and others.
BENCHMARK_CAPTURE(step_bench, nmpc_er_N20, "nmpc", "horizon = 20\n", true)
    ->Iterations(2000)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(step_bench, nmpc_er, "nmpc", "", true)->Iterations(2000)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(step_bench, nmpc_er_N60, "nmpc", "horizon = 60\n", true)
    ->Iterations(1000)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(step_bench, nmpc_er_N40, "nmpc", "horizon = 40\n", true)
    ->Iterations(2000)
    ->Unit(benchmark::kMicrosecond);
// The horizon against the step time (docs/mpc.md, "Horizon"): condensed, the schedule frozen, 10 blocks
// unless N is smaller.
BENCHMARK_CAPTURE(step_bench, lpv_mpc_N10, "lpv-mpc",
                  "scheduling = \"frozen\"\nhorizon = 10\ninput_blocks = 10\n")
    ->Iterations(14000)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(step_bench, lpv_mpc_N20_B10, "lpv-mpc",
                  "scheduling = \"frozen\"\nhorizon = 20\ninput_blocks = 10\n")
    ->Iterations(14000)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(step_bench, lpv_mpc_N50_B10, "lpv-mpc",
                  "scheduling = \"frozen\"\nhorizon = 50\ninput_blocks = 10\n")
    ->Iterations(14000)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(step_bench, lpv_mpc_N200_B10, "lpv-mpc",
                  "scheduling = \"frozen\"\nhorizon = 200\ninput_blocks = 10\n")
    ->Iterations(14000)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(step_bench, lpv_mpc_N100_B20, "lpv-mpc",
                  "scheduling = \"frozen\"\nhorizon = 100\ninput_blocks = 20\n")
    ->Iterations(14000)
    ->Unit(benchmark::kMicrosecond);
// Without blocking at N = 100: 400 condensed variables, or FMPC's Riccati over 100 stages.
BENCHMARK_CAPTURE(step_bench, lpv_mpc_N100_unblocked, "lpv-mpc",
                  "scheduling = \"frozen\"\nhorizon = 100\ninput_blocks = 0\n")
    ->Iterations(1400)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(step_bench, lpv_mpc_N100_stagewise, "lpv-mpc",
                  "scheduling = \"frozen\"\nhorizon = 100\ninput_blocks = 0\nformulation = \"stagewise\"\n")
    ->Iterations(1400)
    ->Unit(benchmark::kMicrosecond);
// The slides' controller (horizon 10, no blocking), condensed and stage-wise (FMPC real-time mode).
BENCHMARK_CAPTURE(step_bench, lpv_mpc_slides, "lpv-mpc", "tuning = \"slides\"\n")
    ->Iterations(14000)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(step_bench, lpv_mpc_slides_stagewise, "lpv-mpc",
                  "tuning = \"slides\"\nformulation = \"stagewise\"\n")
    ->Iterations(14000)
    ->Unit(benchmark::kMicrosecond);
// The coarser real-time setting of the seed (kappa 1e-3, at most 5 Newton steps).
BENCHMARK_CAPTURE(step_bench, lpv_mpc_kappa1e - 3_5steps, "lpv-mpc", "kappa = 1e-3\nnewton_steps = 5\n")
    ->Iterations(14000)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(step_bench, lpv_mpc_exact, "lpv-mpc-exact")
    ->Iterations(1400)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(step_bench, clipped_mpc, "clipped-mpc")->Iterations(14000)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(step_bench, optimal_mpc, "optimal-mpc")->Iterations(1400)->Unit(benchmark::kMicrosecond);
