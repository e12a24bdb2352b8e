#include "semiactive/ecu_link/ecu_server.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>

namespace semiactive::ecu_link {

using ecu::CommandPacket;
using ecu::ControlUnit;
using ecu::DecodeError;
using ecu::HelloPacket;
using ecu::kMaxPacketSize;
using ecu::MeasurementPacket;
using ecu::PacketKind;
namespace command_flag = ecu::command_flag;
namespace hello_flag = ecu::hello_flag;

EcuServer::EcuServer(ControlUnit& unit, UdpSocket& socket, const EcuServerSettings& settings)
    : unit_(unit), socket_(socket), settings_(settings) {
  if (settings_.fingerprint.ts == 0.0)
    settings_.fingerprint = ecu::make_link_fingerprint(unit.ts(), unit.measurements(),
                                                       unit.car().parameters(), unit.controller_name());
  settings_.sequence_window = std::max<std::uint32_t>(1, settings_.sequence_window);
}

bool EcuServer::accepted_sender(const SocketAddress& from) const noexcept {
  const std::optional<SocketAddress>& peer = settings_.peer;
  if (!peer) return true;
  return peer->raw.sin_port == 0 ? peer->same_host(from) : *peer == from;
}

void EcuServer::run(const std::atomic<bool>& stop) {
  const std::int64_t period_ns = std::llround(unit_.ts() * 1e9);
  const std::int64_t watchdog_ns = period_ns * std::max(1, settings_.watchdog_periods);
  const std::int64_t idle_ns = std::llround(settings_.idle_exit_s * 1e9);
  constexpr std::int64_t kPoll = 100'000'000;  // how often the stop flag is looked at [ns]
  std::array<std::byte, kMaxPacketSize> in{};
  SocketAddress from;
  std::int64_t idle_since = monotonic_ns();
  while (!stop.load(std::memory_order_relaxed)) {
    const std::int64_t now = monotonic_ns();
    std::int64_t deadline = now + kPoll;
    if (have_last_ && !watchdog_active_) deadline = std::min(deadline, last_valid_ns_ + watchdog_ns);
    if (idle_ns > 0) deadline = std::min(deadline, idle_since + idle_ns);
    const long n = socket_.receive(in, deadline, from);
    const std::int64_t arrival = monotonic_ns();
    if (n >= 0) {
      ++counters_.received;
      const long answered = counters_.answered;
      if (!handle(std::span<const std::byte>(in.data(), static_cast<std::size_t>(n)), from, arrival)) return;
      if (counters_.answered != answered) idle_since = arrival;
      continue;
    }
    if (have_last_ && !watchdog_active_ && arrival >= last_valid_ns_ + watchdog_ns) trip_watchdog(arrival);
    if (idle_ns > 0 && arrival >= idle_since + idle_ns) {
      std::fprintf(stderr, "ecu: no valid packet for %.1f s: stopping\n", settings_.idle_exit_s);
      return;
    }
  }
}

void EcuServer::trip_watchdog(std::int64_t now_ns) noexcept {
  watchdog_active_ = true;
  ++counters_.watchdog_trips;
  counters_.last_watchdog_reaction_ms = static_cast<double>(now_ns - last_valid_ns_) * 1e-6;
  answer_ = CommandPacket{};
  answer_.sequence = last_sequence_;
  answer_.flags = command_flag::watchdog;
  answer_.time = last_time_;
  answer_.damping = unit_.bounds().nominal;
  answer_.state = unit_.state();
  answer_.road = unit_.road();
  if (session_)
    socket_.send_to(std::span<const std::byte>(out_.data(), ecu::encode(answer_, out_)), *session_);
  std::fprintf(stderr,
               "ecu: watchdog: no valid measurement for %.2f ms (%d periods): nominal damping commanded\n",
               counters_.last_watchdog_reaction_ms, settings_.watchdog_periods);
}

bool EcuServer::in_window(const MeasurementPacket& m) noexcept {
  if (!have_last_) return true;  // the first measurement of a session anchors the window
  // Modulo 2^32: a packet behind the last one is a huge distance ahead, beyond any window.
  const std::uint32_t ahead = m.sequence - last_sequence_;
  const double window_s = static_cast<double>(settings_.sequence_window) * unit_.ts();
  if (ahead == 0 || ahead > 0x80000000u || !(m.time > last_time_)) {
    ++counters_.stale;
    return false;
  }
  if (ahead > settings_.sequence_window || !(m.time - last_time_ <= window_s)) {
    ++counters_.out_of_window;
    return false;
  }
  return true;
}

void EcuServer::handle_hello(const HelloPacket& hello, const SocketAddress& from) noexcept {
  // While a bench is served (its measurements keep the watchdog quiet) no other one can take the session.
  const bool busy = session_ && !(from == *session_) && have_last_ && !watchdog_active_;
  if (busy) {
    ++counters_.foreign_sender;
    return;
  }
  // The message allocates (once a session, not per period); without memory the hello is refused.
  bool agree = false;
  try {
    const std::string mismatch = ecu::describe_mismatch(settings_.fingerprint, hello.fingerprint);
    agree = mismatch.empty();
    if (agree) {
      std::fprintf(stderr, "ecu: session with %s opened\n", from.to_string().c_str());
    } else {
      std::fprintf(stderr, "ecu: hello from %s refused: %s (here: the ECU, there: the bench)\n",
                   from.to_string().c_str(), mismatch.c_str());
    }
  } catch (const std::exception&) {
    agree = false;
  }
  hello_answer_ = HelloPacket{};
  hello_answer_.sequence = hello.sequence;
  hello_answer_.fingerprint = settings_.fingerprint;
  if (agree) {
    hello_answer_.flags = hello_flag::accepted;
    session_ = from;
    have_last_ = false;  // a new session: its first measurement anchors the window
    watchdog_active_ = false;
  } else {
    ++counters_.config_mismatch;
  }
  socket_.send_to(
      std::span<const std::byte>(out_.data(), ecu::encode(hello_answer_, PacketKind::hello_answer, out_)),
      from);
}

bool EcuServer::handle(std::span<const std::byte> datagram, const SocketAddress& from,
                       std::int64_t now_ns) noexcept {
  ecu::decode(datagram, decoded_);
  switch (decoded_.error) {
    case DecodeError::none:
      break;
    case DecodeError::bad_version:
      ++counters_.bad_version;
      return true;
    case DecodeError::bad_checksum:
      ++counters_.bad_checksum;
      return true;
    default:
      ++counters_.malformed;
      return true;
  }
  if (!accepted_sender(from)) {
    ++counters_.foreign_sender;
    return true;
  }
  if (decoded_.kind == PacketKind::hello) {
    handle_hello(decoded_.hello, from);
    return true;
  }
  if (decoded_.kind != PacketKind::measurement && decoded_.kind != PacketKind::stop) {
    ++counters_.malformed;  // commands and hello answers go the other way
    return true;
  }
  if (!session_) {
    ++counters_.no_session;
    return true;
  }
  // Only the bench of the session, to the port: another process on its host is a foreign sender.
  if (!(from == *session_)) {
    ++counters_.foreign_sender;
    return true;
  }
  if (decoded_.kind == PacketKind::stop) return false;
  const MeasurementPacket& m = decoded_.measurement;
  if (!std::isfinite(m.time)) {
    ++counters_.malformed;
    return true;
  }
  if (!in_window(m)) return true;
  if (have_last_) counters_.sequence_gaps += static_cast<long>(m.sequence - last_sequence_ - 1);
  if (watchdog_active_)
    std::fprintf(stderr, "ecu: valid measurements again (sequence %u): control resumed\n", m.sequence);
  have_last_ = true;
  watchdog_active_ = false;
  last_sequence_ = m.sequence;
  last_time_ = m.time;
  last_valid_ns_ = now_ns;

  const std::int64_t start = monotonic_ns();
  if (std::isfinite(m.speed_mps)) unit_.set_speed(m.speed_mps);
  const control::DampingCommand& command = unit_.step(m.y, m.damping_in_force, m.time);
  const std::int64_t compute_ns = monotonic_ns() - start;
  answer_.sequence = m.sequence;
  answer_.flags = (command.fallback ? command_flag::fallback : 0u) |
                  (unit_.estimate_ok() ? command_flag::estimate_ok : 0u);
  answer_.time = m.time;
  answer_.send_clock_ns = m.send_clock_ns;
  answer_.damping = command.damping;
  answer_.state = unit_.state();
  answer_.road = unit_.road();
  answer_.solver_iterations = command.solver_iterations;
  answer_.compute_ns = static_cast<std::uint32_t>(std::min<std::int64_t>(compute_ns, 0xFFFFFFFF));
  socket_.send_to(std::span<const std::byte>(out_.data(), ecu::encode(answer_, out_)), from);
  ++counters_.answered;
  counters_.compute_us_max = std::max(counters_.compute_us_max, static_cast<double>(compute_ns) * 1e-3);
  return true;
}

}  // namespace semiactive::ecu_link
