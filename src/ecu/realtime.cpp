#include "semiactive/ecu/realtime.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <cerrno>
#include <cstring>

namespace semiactive::ecu {

RealtimeResult enter_realtime(int priority) {
  RealtimeResult r;
  sched_param p{};
  p.sched_priority = priority;
  const int error = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p);
  if (error == 0) {
    r.fifo = true;
  } else {
    r.warnings.push_back("SCHED_FIFO priority " + std::to_string(priority) + " refused (" +
                         std::strerror(error) + "): running with the ordinary scheduler");
  }
  if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
    r.locked = true;
  } else {
    r.warnings.push_back(std::string("mlockall refused (") + std::strerror(errno) +
                         "): memory may be paged out during the loop");
  }
  return r;
}

}  // namespace semiactive::ecu
