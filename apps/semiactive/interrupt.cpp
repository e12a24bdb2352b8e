#include "interrupt.hpp"

#include <csignal>

namespace semiactive::apps {

namespace {
volatile std::sig_atomic_t flag = 0;
struct sigaction previous_int, previous_term;

extern "C" void on_signal(int) {
  flag = 1;
}
}  // namespace

bool interrupted() {
  return flag != 0;
}

InterruptScope::InterruptScope() {
  flag = 0;
  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;  // no SA_RESTART: a blocking wait returns EINTR and the caller sees the flag
  sigaction(SIGINT, &action, &previous_int);
  sigaction(SIGTERM, &action, &previous_term);
}

InterruptScope::~InterruptScope() {
  sigaction(SIGINT, &previous_int, nullptr);
  sigaction(SIGTERM, &previous_term, nullptr);
}

}  // namespace semiactive::apps
