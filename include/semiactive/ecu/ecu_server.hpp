#pragma once
/// The ECU side of the link: waits for measurement packets (packet.hpp), runs the control unit on each
/// valid one and answers with the command, paced by the packets. Whatever is malformed, of another
/// layout version, fails its checksum, comes from another sender, or is stale (a sequence number or time
/// stamp not above the last accepted one: duplicated or out of order) is dropped and counted, never acted
/// on. A watchdog commands the nominal damping (a command packet flagged `watchdog`) when no valid
/// measurement has come for `watchdog_periods` periods.
#include <atomic>
#include <cstdint>
#include <optional>

#include <nlohmann/json.hpp>

#include "semiactive/ecu/control_unit.hpp"
#include "semiactive/ecu/packet.hpp"
#include "semiactive/ecu/udp_socket.hpp"

namespace semiactive::ecu {

struct EcuServerSettings {
  /// Periods (of the unit's Ts) without a valid measurement before the watchdog commands nominal damping.
  int watchdog_periods = 3;
  /// The only sender accepted (port 0: any port of that host). Empty: the first valid sender, kept.
  std::optional<SocketAddress> peer;
  /// Return after this long without a valid packet [s]; 0: never (only a stop packet or the stop flag).
  double idle_exit_s = 0.0;
};

/// What the server saw, for its report.
struct EcuCounters {
  long received = 0;     ///< datagrams
  long answered = 0;     ///< measurements acted on
  long malformed = 0;    ///< short, wrong magic, kind or size
  long bad_version = 0;  ///< another layout version
  long bad_checksum = 0;
  long foreign_sender = 0;  ///< not the configured (or first) sender
  long stale = 0;           ///< duplicated or out of order
  long sequence_gaps = 0;   ///< sequence numbers never received (lost on the way or dropped)
  long watchdog_trips = 0;
  double last_watchdog_reaction_ms = 0.0;  ///< from the last valid packet to the nominal command [ms]
  double compute_us_max = 0.0;             ///< longest control step [us]
  nlohmann::json to_json() const;
};

class EcuServer {
 public:
  /// The unit and the socket must outlive the server.
  EcuServer(ControlUnit& unit, UdpSocket& socket, const EcuServerSettings& settings);

  /// Serves until a stop packet from the peer, `stop` becoming true (checked at least every 100 ms) or the
  /// idle time. Allocates nothing in its loop.
  void run(const std::atomic<bool>& stop);
  const EcuCounters& counters() const noexcept { return counters_; }

 private:
  /// Handles one datagram; false when it was a stop packet from the peer.
  bool handle(std::span<const std::byte> datagram, const SocketAddress& from, std::int64_t now_ns) noexcept;
  void trip_watchdog(std::int64_t now_ns) noexcept;
  bool accepted_sender(const SocketAddress& from) const noexcept;

  ControlUnit& unit_;
  UdpSocket& socket_;
  EcuServerSettings settings_;
  EcuCounters counters_;
  std::optional<SocketAddress> peer_;
  bool have_last_ = false, watchdog_active_ = false;
  std::uint32_t last_sequence_ = 0;
  double last_time_ = 0.0;
  std::int64_t last_valid_ns_ = 0;
  DecodedPacket decoded_;
  CommandPacket answer_;
  std::array<std::byte, kMaxPacketSize> out_{};
};

}  // namespace semiactive::ecu
