#pragma once
/// Runs a program as a child process (no shell) and says how it ended, so that a program that could not be
/// started (no such interpreter), one that failed (its exit status) and one stopped by a signal (Ctrl-C)
/// are told apart; std::system folds the three into one number.
#include <string>
#include <vector>

namespace semiactive::apps {

struct ChildResult {
  enum class Outcome { exited, signalled, not_started };
  Outcome outcome = Outcome::not_started;
  int code = 0;       ///< exit status (exited), signal number (signalled) or errno (not_started)
  std::string error;  ///< not_started: why, e.g. "No such file or directory"

  bool succeeded() const { return outcome == Outcome::exited && code == 0; }
  /// "exited with status 3", "stopped by signal 2 (Interrupt)", "could not be started: ...".
  std::string describe() const;
};

/// Runs argv[0] (looked up in PATH when it has no '/') with the arguments argv[1..] and waits for it.
/// `quiet`: its stdout and stderr go to /dev/null. The child shares the terminal's process group, so a
/// Ctrl-C reaches it too.
ChildResult run_child(const std::vector<std::string>& argv, bool quiet = false);

}  // namespace semiactive::apps
