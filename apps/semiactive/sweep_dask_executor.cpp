#include "sweep_dask_executor.hpp"

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <thread>

#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "python_support.hpp"
#include "semiactive/sim/simulation_log.hpp"

namespace semiactive::apps {

namespace {

/// The driver as a child process whose stdout this process reads; killed if abandoned.
class ChildProcess {
 public:
  explicit ChildProcess(const std::string& command) {
    int fds[2];
    if (pipe(fds) != 0) throw std::runtime_error("sweep: cannot create a pipe for the Dask driver");
    pid_ = fork();
    if (pid_ < 0) throw std::runtime_error("sweep: cannot start the Dask driver");
    if (pid_ == 0) {
      close(fds[0]);
      dup2(fds[1], STDOUT_FILENO);
      close(fds[1]);
      execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    close(fds[1]);
    out_ = fdopen(fds[0], "r");
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  ~ChildProcess() {
    if (pid_ > 0) {
      kill(pid_, SIGTERM);
      (void)wait();
    }
    if (out_ != nullptr) std::fclose(out_);
  }
  /// The next line without its newline; false at the end of the output.
  bool read_line(std::string& line) {
    line.clear();
    int c = 0;
    while ((c = std::fgetc(out_)) != EOF) {
      if (c == '\n') return true;
      line.push_back(static_cast<char>(c));
    }
    return !line.empty();
  }
  /// Waits for the child; its exit status (-1 when killed by a signal).
  int wait() {
    int status = 0;
    const pid_t pid = pid_;
    pid_ = -1;
    if (waitpid(pid, &status, 0) < 0) return -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

 private:
  pid_t pid_ = -1;
  FILE* out_ = nullptr;
};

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
  environment_ = "PYTHONPATH=" + shell_quote(path);
  const std::optional<std::string> python =
      find_python("semiactive, distributed, tqdm", "PYTHONPATH=" + path);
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
  if (!settings_.scheduler.empty()) return "the Dask cluster at " + settings_.scheduler;
  const unsigned workers = settings_.workers > 0 ? settings_.workers : concurrency();
  return "a Dask LocalCluster of " + std::to_string(workers) + " workers";
}

void DaskExecutor::execute(const std::vector<sweep::SweepRun>& runs,
                           const std::function<void(const sweep::SweepResult&)>& on_result) {
  if (runs.empty()) return;
  nlohmann::json tasks = {{"sweep_file", std::filesystem::absolute(settings_.sweep_file).string()},
                          {"indices", nlohmann::json::array()}};
  for (const sweep::SweepRun& r : runs) tasks["indices"].push_back(r.index);
  const std::filesystem::path list = settings_.out / "dask-tasks.json";
  sim::write_file_atomically(list, tasks.dump());

  // exec: the shell becomes the driver, so that killing the child stops the driver itself.
  std::string command = "exec env " + environment_ + " " + shell_quote(python_) +
                        " -m semiactive.dask_driver " + shell_quote(list.string());
  if (!settings_.scheduler.empty()) command += " --scheduler " + shell_quote(settings_.scheduler);
  if (settings_.workers > 0) command += " --workers " + std::to_string(settings_.workers);

  ChildProcess driver(command);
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
  const int status = driver.wait();
  if (status != 0 || reported != runs.size())
    throw std::runtime_error("sweep: the Dask driver stopped (exit status " + std::to_string(status) +
                             ") after " + std::to_string(reported) + " of " + std::to_string(runs.size()) +
                             " runs; the rows written are kept, --resume continues");
  std::filesystem::remove(list);
}

}  // namespace semiactive::apps
