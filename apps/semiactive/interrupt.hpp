#pragma once
/// Ctrl-C (SIGINT) and SIGTERM for a long command: while an InterruptScope lives, the signal only sets a
/// flag, which the command polls between its steps to stop cleanly (write what it has, say it was
/// stopped, exit 130) instead of dying half-way through a file or being mistaken for a failed child.
#include <stdexcept>

namespace semiactive::apps {

/// True once SIGINT or SIGTERM arrived inside an InterruptScope.
bool interrupted();

/// Installs the flag-setting handlers; the previous ones are restored when it ends.
class InterruptScope {
 public:
  InterruptScope();
  ~InterruptScope();
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;
};

/// Thrown by a command that was stopped by the user: main prints the message and exits with `code`
/// (130, the shell's code for a SIGINT).
class CommandInterrupted : public std::runtime_error {
 public:
  explicit CommandInterrupted(const std::string& message, int code = 130)
      : std::runtime_error(message), code_(code) {}
  int code() const { return code_; }

 private:
  int code_;
};

}  // namespace semiactive::apps
