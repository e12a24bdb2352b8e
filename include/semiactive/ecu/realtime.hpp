#pragma once
/// Asks the operating system for real-time treatment of the calling thread: the SCHED_FIFO policy and
/// all memory locked (no page fault in the loop). Either is refused without the privilege
/// (CAP_SYS_NICE, RLIMIT_RTPRIO, RLIMIT_MEMLOCK); the loop then runs as an ordinary process.
#include <string>
#include <vector>

namespace semiactive::ecu {

struct RealtimeResult {
  bool fifo = false;                  ///< SCHED_FIFO granted
  bool locked = false;                ///< mlockall(MCL_CURRENT | MCL_FUTURE) granted
  std::vector<std::string> warnings;  ///< one per refusal, with the system's reason
};

/// priority 1..99 for SCHED_FIFO.
RealtimeResult enter_realtime(int priority);

}  // namespace semiactive::ecu
