#pragma once
/// The bench side of the link: the simulated car talks to a remote ECU. It plugs into the ordinary closed
/// loop (sim::run_closed_loop) as two parts that share one link:
///  - controller(): a control::Controller that sends each period's measurement (and the damping in force)
///    to the ECU and returns the ECU's command;
///  - estimator(): an observer::StateEstimator that hands the loop's log the ECU's estimate (the ECU
///  estimates)
///    and passes the damping in force of the simulated dampers to the packet.
/// Real time: period k starts at t0 + k Ts on CLOCK_MONOTONIC; the command must be back before the next
/// period starts, else the deadline is missed and the previous command is held (a damper keeps its valve
/// current). Lock-step: the bench waits for each answer (the loop runs as fast as the ECU answers), so the
/// run equals the simulation with the same estimator and law.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "semiactive/control/controller.hpp"
#include "semiactive/ecu/link_fingerprint.hpp"
#include "semiactive/ecu/packet.hpp"
#include "semiactive/ecu_link/udp_socket.hpp"
#include "semiactive/model/damping_bounds.hpp"
#include "semiactive/observer/state_estimator.hpp"

namespace semiactive::hil {

struct HilSettings {
  ecu_link::SocketAddress ecu;
  bool lock_step = false;
  double ts = 0.005;  ///< control period [s]
  long periods = 0;   ///< of the run (storage is sized for it)
  /// Lock-step: how long to wait for an answer before the ECU is declared silent [s].
  double answer_timeout_s = 2.0;
  /// Send the ECU the stop packet once the last period is answered (before the loop writes its logs,
  /// which would otherwise look like a cut link to the ECU's watchdog).
  bool stop_ecu_at_end = true;
  /// Sample time [s] from which no more measurements are sent (the link is cut), to measure the
  /// watchdog's reaction; negative: never.
  double cut_link_at_s = -1.0;
  /// What the bench runs (link_fingerprint.hpp), sent in the hello that opens the session.
  ecu::LinkFingerprint fingerprint;
};

/// How the hello that opens a run went.
struct SessionOpening {
  bool answered = false;     ///< the ECU answered within the time given
  bool accepted = false;     ///< the ECU opened the session (its fingerprint agreed with the bench's)
  ecu::LinkFingerprint ecu;  ///< the ECU's fingerprint (when answered)
  /// What differs, the bench's configuration "here" and the ECU's "there" (empty: they agree).
  std::string mismatch;
};

/// What the link did over a run (hil.json).
struct LinkFigures {
  long periods = 0;           ///< control periods run
  long sent_packets = 0;      ///< measurements sent (the periods before a cut)
  long missed_deadlines = 0;  ///< periods whose command was not back before the next one (none after a cut)
  long late_packets = 0;      ///< answers that came after their deadline
  long lost_packets = 0;      ///< periods never answered (none after a cut)
  long bad_packets = 0;       ///< datagrams dropped: malformed, checksum, foreign sender, unknown sequence
  long bench_overruns = 0;    ///< periods the bench itself started more than Ts late
  long watchdog_packets = 0;  ///< nominal commands sent by the ECU's watchdog
  /// From the last measurement sent to the watchdog's command [ms] (-1: none came).
  double watchdog_reaction_ms = -1.0;
  /// Lock-step: an answer did not come within answer_timeout_s.
  bool ecu_silent = false;
  /// Per answered period, send to receipt [us].
  std::vector<double> round_trip_us;
  /// Per answered period, the ECU's own step time [us].
  std::vector<double> ecu_compute_us;
  /// The figures with the round-trip percentiles (p50, p99, p99.9, max) under the keys of hil.json, and
  /// those of the ECU's step time (ecu_compute_us_*).
  nlohmann::json to_json() const;
};

class HilBench {
 public:
  /// Opens a socket on any free port of the host that reaches `settings.ecu`.
  HilBench(const HilSettings& settings, const model::DampingBounds& bounds);
  ~HilBench();

  /// Sends the hello (again every 100 ms) until the ECU answers or `timeout_s` passes. Call before the run.
  SessionOpening open_session(double timeout_s);

  /// The two halves for sim::RunOptions; both refer to this bench, which must outlive the run.
  std::unique_ptr<control::Controller> controller();
  std::unique_ptr<observer::StateEstimator> estimator();

  /// Collects the answers still on the way (for `linger_s`), counts the lost ones, and returns the figures.
  const LinkFigures& finish(double linger_s);
  const LinkFigures& figures() const noexcept { return figures_; }

 private:
  class Forwarder;
  class Estimate;
  control::DampingCommand exchange(const control::ControllerInput& input) noexcept;
  void send_stop() noexcept;
  enum class Received { answer, watchdog, timed_out };
  /// Reads datagrams until `deadline_ns`, the answer to `sequence` or a watchdog command, whichever first.
  Received receive_answer(std::uint32_t sequence, std::int64_t deadline_ns) noexcept;

  HilSettings settings_;
  model::DampingBounds bounds_;
  ecu_link::UdpSocket socket_;
  LinkFigures figures_;
  std::vector<std::uint8_t> answered_;  ///< per period
  control::DampingCommand held_;        ///< the command in force
  model::CornerVector damping_in_force_;
  model::StateVector state_ = model::StateVector::Zero();
  model::CornerVector road_ = model::CornerVector::Zero();
  bool estimate_ok_ = true;
  std::int64_t t0_ns_ = 0, last_send_ns_ = 0;
  std::uint32_t period_ = 0, sent_ = 0;
  bool cut_ = false;
  ecu::DecodedPacket decoded_;
  std::array<std::byte, ecu::kMaxPacketSize> buffer_{};
};

}  // namespace semiactive::hil
