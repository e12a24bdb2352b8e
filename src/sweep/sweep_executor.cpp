#include "semiactive/sweep/sweep_executor.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>

namespace semiactive::sweep {

void parallel_for(unsigned threads, std::size_t count, const std::function<void(std::size_t)>& task) {
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto worker = [&] {
    while (!stop) {
      const std::size_t i = next++;
      if (i >= count) return;
      try {
        task(i);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        stop = true;
      }
    }
  };
  const std::size_t n = std::min<std::size_t>(std::max(threads, 1u), count);
  {
    std::vector<std::jthread> pool;
    for (std::size_t t = 1; t < n; ++t) pool.emplace_back(worker);
    worker();  // this thread is one of the pool
  }
  if (error) std::rethrow_exception(error);
}

ThreadPoolExecutor::ThreadPoolExecutor(unsigned threads)
    : threads_(threads > 0 ? threads : std::max(1u, std::thread::hardware_concurrency())) {}

void ThreadPoolExecutor::execute(const std::vector<SweepRun>& runs,
                                 const std::function<void(const SweepResult&)>& on_result) {
  std::mutex report;
  parallel_for(threads_, runs.size(), [&](std::size_t i) {
    const SweepResult result = run_sweep_task(runs[i]);
    const std::lock_guard<std::mutex> lock(report);
    on_result(result);
  });
}

}  // namespace semiactive::sweep
