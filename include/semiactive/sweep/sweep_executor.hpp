#pragma once
/// Where a sweep's runs are executed. The sweep hands an executor the runs and a callback; the executor
/// runs each one with run_sweep_task (here, or on another machine from the run's description) and reports
/// every result as it finishes. The local pool of threads is ThreadPoolExecutor; a cluster executor
/// implements the same interface.
#include <functional>
#include <vector>

#include "semiactive/sweep/sweep_run.hpp"
#include "semiactive/sweep/sweep_task.hpp"

namespace semiactive::sweep {

class SweepExecutor {
 public:
  virtual ~SweepExecutor() = default;
  /// Runs every run once and calls `on_result` for each result, one call at a time (never concurrently),
  /// in the order runs finish; returns when all have been reported. An exception from `on_result` stops
  /// the execution (runs already started finish) and is rethrown.
  virtual void execute(const std::vector<SweepRun>& runs,
                       const std::function<void(const SweepResult&)>& on_result) = 0;
  /// How many runs proceed at once (for the progress estimate).
  virtual unsigned concurrency() const = 0;
};

/// Runs on `threads` local threads (0: the hardware concurrency, at least 1).
class ThreadPoolExecutor final : public SweepExecutor {
 public:
  explicit ThreadPoolExecutor(unsigned threads = 0);
  void execute(const std::vector<SweepRun>& runs,
               const std::function<void(const SweepResult&)>& on_result) override;
  unsigned concurrency() const override { return threads_; }

 private:
  unsigned threads_;
};

/// Calls task(i) for every i in [0, count) on up to `threads` threads (each i once); returns when all
/// have returned. The first exception a task throws stops the handing out of new indices and is rethrown.
void parallel_for(unsigned threads, std::size_t count, const std::function<void(std::size_t)>& task);

}  // namespace semiactive::sweep
