#include "sweep_dask_executor.hpp"

#include <cstdlib>
#include <stdexcept>
#include <thread>

#include <nlohmann/json.hpp>

#include "child_process.hpp"
#include "python_support.hpp"
#include "semiactive/metrics/simulation_log.hpp"

namespace semiactive::apps {

namespace {

sweep::SweepResult parse_result(const std::string& line) {
  const nlohmann::json j = nlohmann::json::parse(line);
  sweep::SweepResult r;
  r.index = j.at("index").get<std::size_t>();
  r.scenario_name = j.value("scenario_name", "");
  r.metrics = j.value("metrics", nlohmann::json(nullptr));
  r.wall_time_s = j.value("wall_time_s", 0.0);
  r.error = j.value("error", "");
  if (r.metrics.is_null() && r.error.empty()) r.error = "the task returned no metrics";
  return r;
}

}  // namespace

DaskExecutor::DaskExecutor(DaskExecutorSettings settings) : settings_(std::move(settings)) {
  std::string path = python_module_directory().string();
  if (const char* existing = std::getenv("PYTHONPATH"); existing != nullptr && *existing != '\0')
    path += std::string(":") + existing;
  environment_ = "PYTHONPATH=" + path;
  const std::optional<std::string> python = find_python("semiactive, distributed, tqdm", environment_);
  if (!python)
    throw std::runtime_error(
        "sweep: --executor dask needs python3 with the semiactive module (built in " +
        python_module_directory().string() +
        "), dask.distributed and tqdm, and none was found (tried $SEMIACTIVE_PYTHON, python3, "
        "/usr/bin/python3); on Debian: apt-get install python3-distributed python3-tqdm");
  python_ = *python;
}

unsigned DaskExecutor::concurrency() const {
  return std::max(1u, std::thread::hardware_concurrency());
}

std::string DaskExecutor::where() const {
  // Which module the workers import matters as much as where they are: an installed program and a
  // build tree each bring their own.
  const std::string module = " (module semiactive from " + python_module_directory().string() + ")";
  if (!settings_.scheduler.empty()) return "the Dask cluster at " + settings_.scheduler + module;
  const unsigned workers = settings_.workers > 0 ? settings_.workers : concurrency();
  return "a Dask LocalCluster of " + std::to_string(workers) + " workers" + module;
}

void DaskExecutor::execute(const std::vector<sweep::SweepRun>& runs,
                           const std::function<void(const sweep::SweepResult&)>& on_result) {
  if (runs.empty()) return;
  nlohmann::json tasks = {{"sweep_file", std::filesystem::absolute(settings_.sweep_file).string()},
                          {"indices", nlohmann::json::array()}};
  for (const sweep::SweepRun& r : runs) tasks["indices"].push_back(r.index);
  const std::filesystem::path list = settings_.out / "dask-tasks.json";
  files::write_file_atomically(list, tasks.dump());

  std::vector<std::string> argv = {python_, "-m", "semiactive.dask_driver", list.string()};
  if (!settings_.scheduler.empty()) argv.insert(argv.end(), {"--scheduler", settings_.scheduler});
  if (settings_.workers > 0) argv.insert(argv.end(), {"--workers", std::to_string(settings_.workers)});

  ChildOutput driver(argv, {environment_});
  if (!driver.started())
    throw std::runtime_error("sweep: the Dask driver (" + python_ + ") " + driver.not_started().describe());
  std::string line;
  std::size_t reported = 0;
  while (driver.read_line(line)) {
    if (line.empty()) continue;
    sweep::SweepResult result;
    try {
      result = parse_result(line);
    } catch (const std::exception& e) {
      throw std::runtime_error("sweep: the Dask driver printed a line that is not a result (" +
                               std::string(e.what()) + "): " + line);
    }
    on_result(result);
    ++reported;
  }
  const ChildResult ended = driver.wait();
  if (!ended.succeeded() || reported != runs.size())
    throw std::runtime_error("sweep: the Dask driver " + ended.describe() + " after " +
                             std::to_string(reported) + " of " + std::to_string(runs.size()) +
                             " runs; the rows written are kept, --resume continues");
  std::filesystem::remove(list);
}

}  // namespace semiactive::apps
