// The ECU's whole period through the C interface: semiactive_step = Kalman filter update + control law,
// on measurements of a car driving over a road that changes every step (a 2 Hz wave of 3 cm under the
// wheels, front and rear out of phase), so the law works as in a drive rather than on a car at rest.
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>

#include "semiactive/io/vehicle_file.hpp"
#include "semiactive/semiactive.h"

namespace {

void capi_step(benchmark::State& state, const char* controller) {
  const std::string vehicle = (semiactive::io::data_directory() / "vehicles" / "sedan.toml").string();
  semiactive_controller* c = nullptr;
  if (semiactive_create(vehicle.c_str(), "[control]\nobserver = \"kalman\"\n", controller, &c) !=
      SEMIACTIVE_OK) {
    state.SkipWithError(semiactive_last_error());
    return;
  }
  double y[8] = {0, 0, 0, 0, 0, 0, 0, 0}, damping[4];
  long k = 0;
  for (auto _ : state) {
    const double t = 0.005 * static_cast<double>(k++);
    const double front = 0.03 * std::sin(2.0 * M_PI * 2.0 * t),
                 rear = 0.03 * std::sin(2.0 * M_PI * 2.0 * t - 1.0);
    y[0] = y[1] = -0.5 * front;  // body accelerations of the order the wave gives [m/s^2]
    y[4] = y[5] = front;
    y[6] = y[7] = rear;
    semiactive_step(c, y, t, damping);
    benchmark::DoNotOptimize(damping);
  }
  semiactive_destroy(c);
}

BENCHMARK_CAPTURE(capi_step, lpv_mpc, "lpv-mpc")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(capi_step, skyhook, "skyhook")->Unit(benchmark::kMicrosecond);

}  // namespace
