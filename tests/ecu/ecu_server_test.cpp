#include "semiactive/ecu/ecu_server.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#include <thread>

#include "semiactive/hil/scenario_control_unit.hpp"
#include "semiactive/io/vehicle_file.hpp"

namespace semiactive::ecu {
namespace {

/// An ECU (skyhook on the slides' car, Kalman filter) served on 127.0.0.1 in a thread, and a car's socket.
struct Link {
  sim::Scenario scenario = [] {
    sim::Scenario s = sim::load_scenario(io::data_directory() / "scenarios" / "slides-bumps.toml");
    s.estimation = sim::Estimation::observer;
    return s;
  }();
  std::unique_ptr<ControlUnit> unit = make_scenario_control_unit(scenario, "skyhook");
  UdpSocket ecu_socket{SocketAddress::parse("127.0.0.1:0")};
  UdpSocket car{SocketAddress::parse("127.0.0.1:0")};
  SocketAddress ecu_address = ecu_socket.local_address();
  std::atomic<bool> stop{false};
  EcuServer server{*unit, ecu_socket, EcuServerSettings{}};
  std::thread thread{[this] { server.run(stop); }};
  std::array<std::byte, kMaxPacketSize> buffer{};

  ~Link() {
    stop = true;
    thread.join();
  }
  std::span<const std::byte> measurement(std::uint32_t sequence, double time) {
    MeasurementPacket m;
    m.sequence = sequence;
    m.time = time;
    m.y.tail<4>().setConstant(0.01);
    return {buffer.data(), encode(m, buffer)};
  }
  /// The next command within `wait_s`, or nullopt.
  std::optional<CommandPacket> answer(double wait_s = 0.5) {
    std::array<std::byte, kMaxPacketSize> in{};
    SocketAddress from;
    const long n = car.receive(in, monotonic_ns() + static_cast<std::int64_t>(wait_s * 1e9), from);
    if (n < 0) return std::nullopt;
    DecodedPacket d;
    decode(std::span<const std::byte>(in.data(), static_cast<std::size_t>(n)), d);
    if (d.error != DecodeError::none || d.kind != PacketKind::command) return std::nullopt;
    return d.command;
  }
};

TEST(EcuServer, AnswersEachValidMeasurementWithItsSequenceAndAnAdmissibleCommand) {
  Link link;
  for (std::uint32_t k = 0; k < 5; ++k) {
    ASSERT_TRUE(link.car.send_to(link.measurement(k, 0.005 * k), link.ecu_address));
    const std::optional<CommandPacket> c = link.answer();
    ASSERT_TRUE(c) << "no answer to " << k;
    EXPECT_EQ(c->sequence, k);
    EXPECT_EQ(c->flags & command_flag::watchdog, 0u);
    for (int i = 0; i < 4; ++i) {
      EXPECT_GE(c->damping(i), link.unit->bounds().c_min);
      EXPECT_LE(c->damping(i), link.unit->bounds().c_max);
    }
  }
}

TEST(EcuServer, DropsAndCountsBadStaleAndForeignPackets) {
  Link link;
  ASSERT_TRUE(link.car.send_to(link.measurement(10, 0.05), link.ecu_address));
  ASSERT_TRUE(link.answer());
  // Damaged checksum.
  std::span<const std::byte> p = link.measurement(11, 0.055);
  std::array<std::byte, kMaxPacketSize> bad{};
  std::memcpy(bad.data(), p.data(), p.size());
  bad[40] ^= std::byte{0x10};
  link.car.send_to(std::span<const std::byte>(bad.data(), p.size()), link.ecu_address);
  // Short.
  link.car.send_to(std::span<const std::byte>(bad.data(), 12), link.ecu_address);
  // Another layout version with a right checksum.
  std::memcpy(bad.data(), p.data(), p.size());
  bad[4] = std::byte{9};
  const std::uint32_t crc = crc32(std::span<const std::byte>(bad.data(), p.size() - 4));
  std::memcpy(bad.data() + p.size() - 4, &crc, 4);
  link.car.send_to(std::span<const std::byte>(bad.data(), p.size()), link.ecu_address);
  // A duplicate and an older one.
  link.car.send_to(link.measurement(10, 0.05), link.ecu_address);
  link.car.send_to(link.measurement(9, 0.045), link.ecu_address);
  // A valid packet from another sender.
  UdpSocket intruder(SocketAddress::parse("127.0.0.1:0"));
  intruder.send_to(link.measurement(12, 0.06), link.ecu_address);
  // None of these is answered; the next valid one is, and the gap (11, 12 never accepted) is counted.
  ASSERT_TRUE(link.car.send_to(link.measurement(13, 0.065), link.ecu_address));
  const std::optional<CommandPacket> c = link.answer();
  ASSERT_TRUE(c);
  EXPECT_EQ(c->sequence, 13u);
  link.stop = true;
  link.thread.join();
  link.thread = std::thread([] {});
  const EcuCounters& n = link.server.counters();
  EXPECT_EQ(n.answered, 2);
  EXPECT_EQ(n.bad_checksum, 1);
  EXPECT_EQ(n.malformed, 1);
  EXPECT_EQ(n.bad_version, 1);
  EXPECT_EQ(n.stale, 2);
  EXPECT_EQ(n.foreign_sender, 1);
  EXPECT_EQ(n.sequence_gaps, 2);
}

TEST(EcuServer, WatchdogCommandsNominalDampingAfterTheStatedPeriodsOfSilence) {
  Link link;
  for (std::uint32_t k = 0; k < 3; ++k) {
    link.car.send_to(link.measurement(k, 0.005 * k), link.ecu_address);
    ASSERT_TRUE(link.answer());
  }
  const std::int64_t last = monotonic_ns();
  const std::optional<CommandPacket> w = link.answer(2.0);
  const double waited_ms = static_cast<double>(monotonic_ns() - last) * 1e-6;
  ASSERT_TRUE(w) << "no watchdog command within 2 s";
  EXPECT_NE(w->flags & command_flag::watchdog, 0u);
  EXPECT_EQ(w->damping, link.unit->bounds().nominal);
  // Never before the stated number of periods (3 x 5 ms) since the last valid packet.
  EXPECT_GE(link.server.counters().last_watchdog_reaction_ms, 15.0);
  EXPECT_GE(waited_ms, 14.0);
  // Valid packets again: answered, control resumes.
  link.car.send_to(link.measurement(3, 0.015), link.ecu_address);
  const std::optional<CommandPacket> c = link.answer();
  ASSERT_TRUE(c);
  EXPECT_EQ(c->flags & command_flag::watchdog, 0u);
  EXPECT_EQ(link.server.counters().watchdog_trips, 1);
}

TEST(EcuServer, AStopPacketFromTheCarEndsTheService) {
  Link link;
  link.car.send_to(link.measurement(0, 0.0), link.ecu_address);
  ASSERT_TRUE(link.answer());
  std::array<std::byte, kMaxPacketSize> stop{};
  link.car.send_to(std::span<const std::byte>(stop.data(), encode_stop(1, stop)), link.ecu_address);
  link.thread.join();  // returns without the stop flag
  link.thread = std::thread([] {});
  EXPECT_EQ(link.server.counters().answered, 1);
}

}  // namespace
}  // namespace semiactive::ecu
