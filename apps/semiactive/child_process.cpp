#include "child_process.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstring>

extern char** environ;

namespace semiactive::apps {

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

ChildResult run_child(const std::vector<std::string>& argv, bool quiet) {
  ChildResult result;
  if (argv.empty()) {
    result.error = "no program";
    return result;
  }
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (quiet) {
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
  }
  pid_t pid = 0;
  // glibc's posix_spawnp reports a failed exec (ENOENT, EACCES) here rather than as exit status 127.
  const int spawn_error = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawn_error != 0) {
    result.code = spawn_error;
    result.error = std::string(std::strerror(spawn_error)) + " (" + argv[0] + ")";
    return result;
  }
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

}  // namespace semiactive::apps
