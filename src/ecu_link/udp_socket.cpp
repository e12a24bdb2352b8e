#include "semiactive/ecu_link/udp_socket.hpp"

#include <arpa/inet.h>

#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>
#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace semiactive::ecu_link {

std::int64_t monotonic_ns() noexcept {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::int64_t>(t.tv_sec) * 1'000'000'000 + t.tv_nsec;
}

void sleep_until(std::int64_t deadline_ns) noexcept {
  timespec t{};
  t.tv_sec = static_cast<time_t>(deadline_ns / 1'000'000'000);
  t.tv_nsec = static_cast<long>(deadline_ns % 1'000'000'000);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &t, nullptr) == EINTR) {
  }
}

SocketAddress SocketAddress::parse(const std::string& host_port) {
  const std::size_t colon = host_port.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == host_port.size())
    throw std::invalid_argument("\"" + host_port + "\": an address must be HOST:PORT (e.g. 127.0.0.1:47100)");
  const std::string host = host_port.substr(0, colon), port_text = host_port.substr(colon + 1);
  char* end = nullptr;
  const long port = std::strtol(port_text.c_str(), &end, 10);
  if (*end != '\0' || port < 0 || port > 65535)
    throw std::invalid_argument("\"" + host_port + "\": port must be an integer 0..65535, got \"" +
                                port_text + "\"");
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* found = nullptr;
  const int error = getaddrinfo(host.c_str(), nullptr, &hints, &found);
  if (error != 0 || found == nullptr)
    throw std::invalid_argument("\"" + host_port + "\": cannot resolve host \"" + host +
                                "\": " + gai_strerror(error));
  SocketAddress a;
  std::memcpy(&a.raw, found->ai_addr, sizeof(sockaddr_in));
  freeaddrinfo(found);
  a.raw.sin_port = htons(static_cast<std::uint16_t>(port));
  return a;
}

std::string SocketAddress::to_string() const {
  char text[INET_ADDRSTRLEN] = {};
  inet_ntop(AF_INET, &raw.sin_addr, text, sizeof(text));
  return std::string(text) + ":" + std::to_string(ntohs(raw.sin_port));
}

bool SocketAddress::operator==(const SocketAddress& other) const noexcept {
  return same_host(other) && raw.sin_port == other.raw.sin_port;
}

bool SocketAddress::same_host(const SocketAddress& other) const noexcept {
  return raw.sin_addr.s_addr == other.raw.sin_addr.s_addr;
}

UdpSocket::UdpSocket(const SocketAddress& local) {
  fd_ = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw std::runtime_error(std::string("cannot open a UDP socket: ") + std::strerror(errno));
  if (bind(fd_, reinterpret_cast<const sockaddr*>(&local.raw), sizeof(local.raw)) != 0) {
    const int error = errno;
    close(fd_);
    fd_ = -1;
    throw std::runtime_error("cannot bind UDP " + local.to_string() + ": " + std::strerror(error));
  }
}

UdpSocket::~UdpSocket() {
  if (fd_ >= 0) close(fd_);
}

UdpSocket::UdpSocket(UdpSocket&& other) noexcept : fd_(other.fd_) {
  other.fd_ = -1;
}

UdpSocket& UdpSocket::operator=(UdpSocket&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) close(fd_);
    fd_ = other.fd_;
    other.fd_ = -1;
  }
  return *this;
}

SocketAddress UdpSocket::local_address() const {
  SocketAddress a;
  socklen_t size = sizeof(a.raw);
  if (getsockname(fd_, reinterpret_cast<sockaddr*>(&a.raw), &size) != 0)
    throw std::runtime_error(std::string("getsockname: ") + std::strerror(errno));
  return a;
}

bool UdpSocket::send_to(std::span<const std::byte> datagram, const SocketAddress& to) noexcept {
  const ssize_t sent = sendto(fd_, datagram.data(), datagram.size(), 0,
                              reinterpret_cast<const sockaddr*>(&to.raw), sizeof(to.raw));
  return sent == static_cast<ssize_t>(datagram.size());
}

long UdpSocket::receive(std::span<std::byte> buffer, std::int64_t deadline_ns, SocketAddress& from) noexcept {
  pollfd p{fd_, POLLIN, 0};
  const std::int64_t wait = deadline_ns - monotonic_ns();
  timespec timeout{};
  if (wait > 0) {
    timeout.tv_sec = static_cast<time_t>(wait / 1'000'000'000);
    timeout.tv_nsec = static_cast<long>(wait % 1'000'000'000);
  }
  const int ready = ppoll(&p, 1, &timeout, nullptr);
  if (ready == 0) return kTimedOut;
  if (ready < 0) return kFailed;
  socklen_t size = sizeof(from.raw);
  const ssize_t n =
      recvfrom(fd_, buffer.data(), buffer.size(), MSG_TRUNC, reinterpret_cast<sockaddr*>(&from.raw), &size);
  if (n < 0) return kFailed;
  // MSG_TRUNC reports the datagram's real length; one longer than the buffer comes back cut to it (no
  // packet of the layout is as long as the receive buffer, so it fails its size check).
  return static_cast<long>(std::min<std::size_t>(static_cast<std::size_t>(n), buffer.size()));
}

}  // namespace semiactive::ecu_link
