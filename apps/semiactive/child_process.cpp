#include "child_process.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>

extern char** environ;

namespace semiactive::apps {

namespace {

/// This process's environment with `changes` (NAME=value) set over it.
std::vector<std::string> child_environment(const std::vector<std::string>& changes) {
  std::vector<std::string> out;
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string entry = *e;
    const std::string name = entry.substr(0, entry.find('=') + 1);
    bool replaced = false;
    for (const std::string& c : changes) replaced = replaced || c.starts_with(name);
    if (!replaced) out.push_back(entry);
  }
  out.insert(out.end(), changes.begin(), changes.end());
  return out;
}

std::vector<char*> pointers(const std::vector<std::string>& strings) {
  std::vector<char*> out;
  for (const std::string& s : strings) out.push_back(const_cast<char*>(s.c_str()));
  out.push_back(nullptr);
  return out;
}

/// posix_spawnp of argv with the environment changes and the file actions; 0 or the errno of the failure
/// (glibc's posix_spawnp reports a failed exec, ENOENT or EACCES, here rather than as exit status 127).
int spawn(pid_t& pid, const std::vector<std::string>& argv, const std::vector<std::string>& environment,
          const posix_spawn_file_actions_t* actions) {
  std::vector<char*> args = pointers(argv);
  const std::vector<std::string> env_strings = child_environment(environment);
  std::vector<char*> env = pointers(env_strings);
  return posix_spawnp(&pid, args[0], actions, nullptr, args.data(), env.data());
}

ChildResult failed_to_start(int error, const std::string& program) {
  ChildResult result;
  result.code = error;
  result.error = std::string(std::strerror(error)) + " (" + program + ")";
  return result;
}

ChildResult wait_for(pid_t pid) {
  ChildResult result;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      result.code = errno;
      result.error = std::string("waitpid: ") + std::strerror(errno);
      return result;
    }
  }
  if (WIFEXITED(status)) {
    result.outcome = ChildResult::Outcome::exited;
    result.code = WEXITSTATUS(status);
  } else {
    result.outcome = ChildResult::Outcome::signalled;
    result.code = WTERMSIG(status);
  }
  return result;
}

}  // namespace

std::string ChildResult::describe() const {
  switch (outcome) {
    case Outcome::exited:
      return "exited with status " + std::to_string(code);
    case Outcome::signalled:
      return "stopped by signal " + std::to_string(code) + " (" + strsignal(code) + ")";
    case Outcome::not_started:
      break;
  }
  return "could not be started: " + error;
}

ChildResult run_child(const std::vector<std::string>& argv, bool quiet,
                      const std::vector<std::string>& environment) {
  if (argv.empty()) {
    ChildResult result;
    result.error = "no program";
    return result;
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (quiet) {
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
  }
  pid_t pid = 0;
  const int spawn_error = spawn(pid, argv, environment, &actions);
  posix_spawn_file_actions_destroy(&actions);
  if (spawn_error != 0) return failed_to_start(spawn_error, argv[0]);
  return wait_for(pid);
}

ChildOutput::ChildOutput(const std::vector<std::string>& argv, const std::vector<std::string>& environment) {
  if (argv.empty()) {
    start_failure_.error = "no program";
    return;
  }
  int fds[2];
  if (pipe(fds) != 0) {
    start_failure_ = failed_to_start(errno, "pipe");
    return;
  }
  // The read end is this process's only: close it in the child (and at any other exec).
  fcntl(fds[0], F_SETFD, FD_CLOEXEC);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
  posix_spawn_file_actions_addclose(&actions, fds[1]);
  pid_t pid = 0;
  const int spawn_error = spawn(pid, argv, environment, &actions);
  posix_spawn_file_actions_destroy(&actions);
  close(fds[1]);
  if (spawn_error != 0) {
    close(fds[0]);
    start_failure_ = failed_to_start(spawn_error, argv[0]);
    return;
  }
  pid_ = pid;
  out_ = fdopen(fds[0], "r");
}

ChildOutput::~ChildOutput() {
  if (pid_ > 0) {
    kill(pid_, SIGTERM);
    (void)wait();
  }
  if (out_ != nullptr) std::fclose(out_);
}

bool ChildOutput::read_line(std::string& line) {
  line.clear();
  if (out_ == nullptr) return false;
  int c = 0;
  while ((c = std::fgetc(out_)) != EOF) {
    if (c == '\n') return true;
    line.push_back(static_cast<char>(c));
  }
  return !line.empty();
}

ChildResult ChildOutput::wait() {
  if (pid_ <= 0) return start_failure_;
  const pid_t pid = pid_;
  pid_ = -1;
  waited_ = true;
  return wait_for(pid);
}

}  // namespace semiactive::apps
