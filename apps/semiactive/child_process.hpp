#pragma once
/// Runs a program as a child process (no shell) and says how it ended, so that a program that could not be
/// started (no such interpreter), one that failed (its exit status) and one stopped by a signal (Ctrl-C)
/// are told apart; std::system folds the three into one number.
#include <sys/types.h>

#include <cstdio>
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
/// `quiet`: its stdout and stderr go to /dev/null. `environment`: NAME=value entries set for the child
/// over this process's environment (values are not shell text: no quoting). The child shares the
/// terminal's process group, so a Ctrl-C reaches it too.
ChildResult run_child(const std::vector<std::string>& argv, bool quiet = false,
                      const std::vector<std::string>& environment = {});

/// A program started as run_child does, whose stdout this process reads line by line as it is written
/// (its stderr stays the terminal's). Stopped with SIGTERM and waited for if abandoned before wait().
class ChildOutput {
 public:
  /// Check started() (not_started() says why when it could not be).
  explicit ChildOutput(const std::vector<std::string>& argv,
                       const std::vector<std::string>& environment = {});
  ChildOutput(const ChildOutput&) = delete;
  ChildOutput& operator=(const ChildOutput&) = delete;
  ~ChildOutput();

  bool started() const { return pid_ > 0 || waited_; }
  /// When it could not be started: the result saying why.
  const ChildResult& not_started() const { return start_failure_; }
  /// The next line without its newline; false at the end of the output.
  bool read_line(std::string& line);
  /// Waits for the child to end and says how it did.
  ChildResult wait();

 private:
  pid_t pid_ = -1;
  bool waited_ = false;
  std::FILE* out_ = nullptr;
  ChildResult start_failure_;
};

}  // namespace semiactive::apps
