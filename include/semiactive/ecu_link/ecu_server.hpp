#pragma once
/// The ECU side of the link: waits for measurement packets (packet.hpp), runs the control unit on each
/// valid one and answers with the command, paced by the packets. A run opens with the bench's hello: the
/// ECU answers with its own configuration fingerprint (Ts, measurement set, vehicle, law) and opens a
/// session with that bench's address and port only when the two agree. Whatever is malformed, of another
/// layout version, fails its checksum, comes from another sender than the session's, comes before a
/// session, or is outside the sequence window (stale: not above the last accepted sequence number or
/// time stamp; out of window: more than `sequence_window` periods ahead) is dropped and counted, never
/// acted on, and does not move the window. A stop packet ends the service only from the session's own
/// address and port. A watchdog commands the nominal damping (a command packet flagged `watchdog`) when no
/// valid measurement has come for `watchdog_periods` periods.
#include <atomic>
#include <cstdint>
#include <optional>

#include "semiactive/ecu/control_unit.hpp"
#include "semiactive/ecu/link_fingerprint.hpp"
#include "semiactive/ecu/packet.hpp"
#include "semiactive/ecu_link/udp_socket.hpp"

namespace semiactive::ecu_link {

struct EcuServerSettings {
  /// Periods (of the unit's Ts) without a valid measurement before the watchdog commands nominal damping.
  int watchdog_periods = 3;
  /// The only sender accepted (port 0: any port of that host). Empty: any sender may open a session.
  std::optional<SocketAddress> peer;
  /// Return after this long without a valid packet [s]; 0: never (only a stop packet or the stop flag).
  double idle_exit_s = 0.0;
  /// A measurement is accepted only up to this many periods (sequence numbers, and Ts of its time stamp)
  /// ahead of the last accepted one; beyond, it is dropped and counted. A bench that lost more than this
  /// opens a new session (hello).
  std::uint32_t sequence_window = 1000;
  /// What this ECU runs (compared with the bench's hello). Ts 0: the unit's Ts, measurement set, vehicle
  /// and law name, with no settings fingerprint.
  ecu::LinkFingerprint fingerprint;
};

/// What the server saw, for its report (as JSON: io::to_json, io/ecu_counters_json.hpp).
struct EcuCounters {
  long received = 0;     ///< datagrams
  long answered = 0;     ///< measurements acted on
  long malformed = 0;    ///< short, wrong magic, kind or size
  long bad_version = 0;  ///< another layout version
  long bad_checksum = 0;
  long foreign_sender = 0;   ///< not the configured peer, or not the session's address and port
  long no_session = 0;       ///< measurements before any accepted hello
  long config_mismatch = 0;  ///< hellos refused: their fingerprint is not this ECU's
  long stale = 0;            ///< duplicated or out of order
  long out_of_window = 0;    ///< too far ahead (sequence number or time stamp)
  long sequence_gaps = 0;    ///< sequence numbers never received (lost on the way or dropped)
  long watchdog_trips = 0;
  double last_watchdog_reaction_ms = 0.0;  ///< from the last valid packet to the nominal command [ms]
  double compute_us_max = 0.0;             ///< longest control step [us]
};

class EcuServer {
 public:
  /// The unit and the socket must outlive the server.
  EcuServer(ecu::ControlUnit& unit, UdpSocket& socket, const EcuServerSettings& settings);

  /// Serves until a stop packet from the session's bench, `stop` becoming true (checked at least every 100
  /// ms) or the idle time. Allocates nothing in its loop but for a hello (its answer and the message that
  /// says whether it was accepted: once a session).
  void run(const std::atomic<bool>& stop);
  const EcuCounters& counters() const noexcept { return counters_; }

 private:
  /// Handles one datagram; false when it was a stop packet from the session's bench.
  bool handle(std::span<const std::byte> datagram, const SocketAddress& from, std::int64_t now_ns) noexcept;
  void handle_hello(const ecu::HelloPacket& hello, const SocketAddress& from) noexcept;
  /// Whether the measurement is in the window; counts it when not.
  bool in_window(const ecu::MeasurementPacket& m) noexcept;
  void trip_watchdog(std::int64_t now_ns) noexcept;
  bool accepted_sender(const SocketAddress& from) const noexcept;

  ecu::ControlUnit& unit_;
  UdpSocket& socket_;
  EcuServerSettings settings_;
  EcuCounters counters_;
  std::optional<SocketAddress> session_;  ///< the bench whose hello was accepted (address and port)
  bool have_last_ = false, watchdog_active_ = false;
  std::uint32_t last_sequence_ = 0;
  double last_time_ = 0.0;
  std::int64_t last_valid_ns_ = 0;
  ecu::DecodedPacket decoded_;
  ecu::CommandPacket answer_;
  ecu::HelloPacket hello_answer_;
  std::array<std::byte, ecu::kMaxPacketSize> out_{};
};

}  // namespace semiactive::ecu_link
