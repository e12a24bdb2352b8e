#include "semiactive/ecu_link/ecu_server.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#include <thread>

#include "semiactive/hil/scenario_control_unit.hpp"
#include "semiactive/io/vehicle_file.hpp"

namespace semiactive::ecu_link {
namespace {

using ecu::CommandPacket;
using ecu::ControlUnit;
using ecu::crc32;
using ecu::decode;
using ecu::DecodedPacket;
using ecu::DecodeError;
using ecu::encode;
using ecu::encode_stop;
using ecu::HelloPacket;
using ecu::kMaxPacketSize;
using ecu::LinkFingerprint;
using ecu::make_link_fingerprint;
using ecu::MeasurementPacket;
using ecu::PacketKind;
using hil::make_scenario_control_unit;
namespace command_flag = ecu::command_flag;
namespace hello_flag = ecu::hello_flag;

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
  /// The session is opened by the car's hello (the ECU's own fingerprint: the same configuration).
  bool opened = open(car);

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
  /// Sends `from`'s hello with `fingerprint` (default: the ECU's own) and returns the answer's flags, or -1.
  long hello(UdpSocket& from, std::optional<LinkFingerprint> fingerprint = std::nullopt) {
    HelloPacket h;
    h.fingerprint = fingerprint ? *fingerprint
                                : make_link_fingerprint(unit->ts(), unit->measurements(),
                                                        unit->car().parameters(), unit->controller_name());
    std::array<std::byte, kMaxPacketSize> out{};
    from.send_to(std::span<const std::byte>(out.data(), encode(h, PacketKind::hello, out)), ecu_address);
    std::array<std::byte, kMaxPacketSize> in{};
    SocketAddress sender;
    const long n = from.receive(in, monotonic_ns() + 1'000'000'000, sender);
    if (n < 0) return -1;
    DecodedPacket d;
    decode(std::span<const std::byte>(in.data(), static_cast<std::size_t>(n)), d);
    if (d.error != DecodeError::none || d.kind != PacketKind::hello_answer) return -1;
    return static_cast<long>(d.hello.flags);
  }
  bool open(UdpSocket& from) { return hello(from) == static_cast<long>(hello_flag::accepted); }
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
  ASSERT_TRUE(link.opened);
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
  // A valid packet from another sender (another port of the bench's host).
  UdpSocket intruder(SocketAddress::parse("127.0.0.1:0"));
  intruder.send_to(link.measurement(12, 0.06), link.ecu_address);
  // A hello from it while the car is served: refused, not answered.
  HelloPacket h;
  std::array<std::byte, kMaxPacketSize> out{};
  intruder.send_to(std::span<const std::byte>(out.data(), encode(h, PacketKind::hello, out)),
                   link.ecu_address);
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
  EXPECT_EQ(n.foreign_sender, 2);
  EXPECT_EQ(n.sequence_gaps, 2);
}

TEST(EcuServer, APacketFarAheadOrBehindIsDroppedAndDoesNotMoveTheWindow) {
  Link link;
  ASSERT_TRUE(link.opened);
  ASSERT_TRUE(link.car.send_to(link.measurement(100, 0.5), link.ecu_address));
  ASSERT_TRUE(link.answer());
  // The lock of issue 25: sequence 0xFFFFFFFF (and far ahead); a time stamp far ahead; one far behind.
  link.car.send_to(link.measurement(0xFFFFFFFFu, 0.505), link.ecu_address);
  link.car.send_to(link.measurement(100 + 1'000'000, 0.505), link.ecu_address);
  link.car.send_to(link.measurement(101, 1e300), link.ecu_address);
  link.car.send_to(link.measurement(102, 0.5 + 1e4), link.ecu_address);
  link.car.send_to(link.measurement(100 - 0x10000, 0.505), link.ecu_address);
  // Nothing is answered; what may come is the watchdog's nominal command (no valid measurement for 15 ms).
  for (std::optional<CommandPacket> c; (c = link.answer(0.2));)
    EXPECT_NE(c->flags & command_flag::watchdog, 0u)
        << "a packet outside the window was answered: " << c->sequence;
  // The real stream goes on and is answered: the window did not move.
  for (std::uint32_t k = 101; k < 104; ++k) {
    ASSERT_TRUE(link.car.send_to(link.measurement(k, 0.005 * k), link.ecu_address));
    const std::optional<CommandPacket> c = link.answer();
    ASSERT_TRUE(c) << "no answer to " << k;
    EXPECT_EQ(c->sequence, k);
  }
  link.stop = true;
  link.thread.join();
  link.thread = std::thread([] {});
  const EcuCounters& n = link.server.counters();
  EXPECT_EQ(n.answered, 4);
  EXPECT_EQ(n.out_of_window, 3);  // 1e6 ahead, and the two time stamps far ahead
  // 0xFFFFFFFF is 101 behind modulo 2^32, as is 100 - 0x10000: both stale.
  EXPECT_EQ(n.stale, 2);
  EXPECT_EQ(n.sequence_gaps, 0);
}

TEST(EcuServer, AStopFromAnotherPortOfTheBenchHostDoesNotEndTheService) {
  Link link;
  ASSERT_TRUE(link.opened);
  link.car.send_to(link.measurement(0, 0.0), link.ecu_address);
  ASSERT_TRUE(link.answer());
  UdpSocket other_port(SocketAddress::parse("127.0.0.1:0"));
  std::array<std::byte, kMaxPacketSize> stop{};
  other_port.send_to(std::span<const std::byte>(stop.data(), encode_stop(1, stop)), link.ecu_address);
  link.car.send_to(link.measurement(1, 0.005), link.ecu_address);
  const std::optional<CommandPacket> c = link.answer();
  ASSERT_TRUE(c) << "the ECU stopped on a stop packet from another port";
  EXPECT_EQ(c->sequence, 1u);
  EXPECT_EQ(link.server.counters().foreign_sender, 1);
}

TEST(EcuServer, AHelloOfAnotherConfigurationOpensNoSession) {
  Link link;
  UdpSocket bench(SocketAddress::parse("127.0.0.1:0"));
  const ControlUnit& u = *link.unit;
  const model::MeasurementSet other_set = u.measurements() == model::MeasurementSet::slides
                                              ? model::MeasurementSet::production
                                              : model::MeasurementSet::slides;
  model::VehicleParameters heavier = u.car().parameters();
  heavier.sprung_mass *= 1.1;
  for (const LinkFingerprint& wrong :
       {make_link_fingerprint(2 * u.ts(), u.measurements(), u.car().parameters(), u.controller_name()),
        make_link_fingerprint(u.ts(), other_set, u.car().parameters(), u.controller_name()),
        make_link_fingerprint(u.ts(), u.measurements(), heavier, u.controller_name()),
        make_link_fingerprint(u.ts(), u.measurements(), u.car().parameters(), "lpv-mpc")}) {
    EXPECT_EQ(link.hello(bench, wrong), 0) << "accepted: " << describe_mismatch(wrong, wrong);
  }
  // Without a session, measurements are not acted on.
  bench.send_to(link.measurement(0, 0.0), link.ecu_address);
  std::array<std::byte, kMaxPacketSize> in{};
  SocketAddress from;
  EXPECT_LT(bench.receive(in, monotonic_ns() + 200'000'000, from), 0);
  EXPECT_EQ(link.server.counters().config_mismatch, 4);
  EXPECT_EQ(link.server.counters().answered, 0);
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
  ASSERT_TRUE(link.opened);
  link.car.send_to(link.measurement(0, 0.0), link.ecu_address);
  ASSERT_TRUE(link.answer());
  std::array<std::byte, kMaxPacketSize> stop{};
  link.car.send_to(std::span<const std::byte>(stop.data(), encode_stop(1, stop)), link.ecu_address);
  link.thread.join();  // returns without the stop flag
  link.thread = std::thread([] {});
  EXPECT_EQ(link.server.counters().answered, 1);
}

}  // namespace
}  // namespace semiactive::ecu_link
