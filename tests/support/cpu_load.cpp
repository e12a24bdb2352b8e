// A competing CPU load for the real-time measurements (BENCHMARKS.md): THREADS threads that spin on
// arithmetic for SECONDS, like `stress --cpu THREADS --timeout SECONDS`.
//   semiactive_cpu_load SECONDS [THREADS=1]
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>
#include <vector>

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s SECONDS [THREADS]\n", argv[0]);
    return 2;
  }
  const double seconds = std::atof(argv[1]);
  const int threads = argc > 2 ? std::atoi(argv[2]) : 1;
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  std::atomic<double> sink{0.0};
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) {
    pool.emplace_back([&] {
      double x = 1.0;
      while (std::chrono::steady_clock::now() < end) {
        for (int i = 0; i < 100000; ++i) x = x * 1.0000001 + 1e-9;
      }
      sink.store(x);
    });
  }
  for (std::thread& t : pool) t.join();
  return sink.load() > 0.0 ? 0 : 1;
}
