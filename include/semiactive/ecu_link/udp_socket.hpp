#pragma once
/// A UDP socket for the ECU link (IPv4, POSIX), and the monotonic clock both ends pace and time with.
/// Set-up throws std::runtime_error naming the address and the system's reason; send and receive never
/// throw and never allocate.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include <netinet/in.h>

namespace semiactive::ecu_link {

/// CLOCK_MONOTONIC [ns].
std::int64_t monotonic_ns() noexcept;
/// Sleeps until CLOCK_MONOTONIC reaches `deadline_ns` (absolute: no drift over a run).
void sleep_until(std::int64_t deadline_ns) noexcept;

/// An IPv4 address and port.
struct SocketAddress {
  sockaddr_in raw{};
  /// Parses "HOST:PORT" (HOST a dotted quad or a name resolved once, PORT 0..65535). Throws
  /// std::invalid_argument naming the text and the reason.
  static SocketAddress parse(const std::string& host_port);
  std::string to_string() const;
  bool operator==(const SocketAddress& other) const noexcept;
  /// Same host, any port.
  bool same_host(const SocketAddress& other) const noexcept;
};

class UdpSocket {
 public:
  static constexpr long kTimedOut = -1;
  static constexpr long kFailed = -2;

  /// Bound to `local` (port 0: any free port).
  explicit UdpSocket(const SocketAddress& local);
  ~UdpSocket();
  UdpSocket(UdpSocket&& other) noexcept;
  UdpSocket& operator=(UdpSocket&& other) noexcept;
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;

  /// The address the socket is bound to (the port chosen when 0 was asked for).
  SocketAddress local_address() const;
  /// True when the whole datagram was handed to the system.
  bool send_to(std::span<const std::byte> datagram, const SocketAddress& to) noexcept;
  /// Waits for one datagram until CLOCK_MONOTONIC reaches `deadline_ns` (a past deadline: only what is
  /// already queued). Returns its size (a datagram larger than `buffer` is cut to it), kTimedOut, or
  /// kFailed on an error or an interrupting signal; `from` gets the sender.
  long receive(std::span<std::byte> buffer, std::int64_t deadline_ns, SocketAddress& from) noexcept;

 private:
  int fd_ = -1;
};

}  // namespace semiactive::ecu_link
