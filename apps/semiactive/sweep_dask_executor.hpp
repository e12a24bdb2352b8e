#pragma once
/// `semiactive sweep --executor dask`: the runs executed on a Dask cluster by the Python driver
/// `python3 -m semiactive.dask_driver`
/// (python/semiactive/dask_driver.py), started as a child process. The driver's workers import the
/// `semiactive` module and run each run by its index in the sweep file (every worker expands the file into
/// the same runs); it prints one JSON line per finished run on its stdout, which this executor hands to
/// the sweep as it arrives (so the rows of DIR/results.csv are written by the same code for every
/// executor). The driver shows its progress (tqdm) on stderr.
#include <filesystem>
#include <string>

#include "semiactive/sweep/sweep_executor.hpp"

namespace semiactive::apps {

struct DaskExecutorSettings {
  std::filesystem::path sweep_file;  ///< what the workers expand
  std::filesystem::path out;         ///< the sweep's folder (the list of runs to do is written there)
  std::string scheduler;             ///< tcp://HOST:PORT; empty: a LocalCluster on this machine
  unsigned workers = 0;              ///< LocalCluster: worker processes (0: the hardware concurrency)
};

class DaskExecutor final : public sweep::SweepExecutor {
 public:
  /// Finds python3 with the module, dask.distributed and tqdm; throws std::runtime_error saying what to
  /// install when there is none.
  explicit DaskExecutor(DaskExecutorSettings settings);
  void execute(const std::vector<sweep::SweepRun>& runs,
               const std::function<void(const sweep::SweepResult&)>& on_result) override;
  /// The local threads that set the runs up before they are sent.
  unsigned concurrency() const override;
  /// "a LocalCluster of N workers" or "the cluster at tcp://..."
  std::string where() const;

 private:
  DaskExecutorSettings settings_;
  std::string python_;
  std::string environment_;  ///< PYTHONPATH=<the module's folder>[:the caller's], for the check and the run
};

}  // namespace semiactive::apps
