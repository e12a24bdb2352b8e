#include "semiactive/hil/hil_bench.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "semiactive/metrics/percentiles.hpp"

namespace semiactive::hil {

namespace {
constexpr std::uint32_t kNoSequence = std::numeric_limits<std::uint32_t>::max();
}  // namespace

nlohmann::json LinkFigures::to_json() const {
  nlohmann::json j = {{"periods", periods},
                      {"sent_packets", sent_packets},
                      {"missed_deadlines", missed_deadlines},
                      {"late_packets", late_packets},
                      {"lost_packets", lost_packets},
                      {"bad_packets", bad_packets},
                      {"bench_overruns", bench_overruns},
                      {"watchdog_packets", watchdog_packets},
                      {"ecu_silent", ecu_silent},
                      {"answered", round_trip_us.size()}};
  if (watchdog_reaction_ms >= 0.0) j["watchdog_reaction_ms"] = watchdog_reaction_ms;
  const auto add = [&j](const std::vector<double>& x, const std::string& prefix) {
    for (const auto& [suffix, p] : {std::pair{"p50", 50.0}, {"p99", 99.0}, {"p999", 99.9}, {"max", 100.0}})
      j[prefix + suffix] = x.empty() ? nlohmann::json(nullptr) : nlohmann::json(metrics::percentile(x, p));
  };
  add(round_trip_us, "round_trip_us_");
  add(ecu_compute_us, "ecu_compute_us_");
  return j;
}

/// The law the closed loop calls: one exchange with the ECU per period.
class HilBench::Forwarder final : public control::Controller {
 public:
  explicit Forwarder(HilBench& bench) : bench_(bench) {}
  std::string_view name() const override { return "remote-ecu"; }
  control::DampingCommand compute(const control::ControllerInput& input) noexcept override {
    return bench_.exchange(input);
  }

 private:
  HilBench& bench_;
};

/// The loop's estimator: the ECU's estimate from its last answer; keeps the damping in force for the packet.
class HilBench::Estimate final : public observer::StateEstimator {
 public:
  explicit Estimate(HilBench& bench) : bench_(bench) {}
  void reset(const model::StateVector& x0, const model::CornerVector& w0) override {
    bench_.state_ = x0;
    bench_.road_ = w0;
  }
  void update(const model::MeasurementVector&, const model::CornerVector& damping_applied,
              double) noexcept override {
    bench_.damping_in_force_ = damping_applied;
  }
  const model::StateVector& state() const noexcept override { return bench_.state_; }
  const model::CornerVector& road() const noexcept override { return bench_.road_; }
  bool last_update_ok() const noexcept override { return bench_.estimate_ok_; }

 private:
  HilBench& bench_;
};

HilBench::HilBench(const HilSettings& settings, const model::DampingBounds& bounds)
    : settings_(settings), bounds_(bounds), socket_([&] {
        ecu_link::SocketAddress any = settings.ecu;
        any.raw.sin_addr.s_addr = htonl(INADDR_ANY);
        any.raw.sin_port = 0;
        return any;
      }()) {
  // One entry per period, and room for the answers' time stamps: nothing grows during the run.
  answered_.assign(static_cast<std::size_t>(std::max(0L, settings.periods)), 0);
  figures_.round_trip_us.reserve(answered_.size());
  figures_.ecu_compute_us.reserve(answered_.size());
  held_.damping = bounds.nominal;
  damping_in_force_ = bounds.nominal;
}

HilBench::~HilBench() = default;

std::unique_ptr<control::Controller> HilBench::controller() {
  return std::make_unique<Forwarder>(*this);
}
std::unique_ptr<observer::StateEstimator> HilBench::estimator() {
  return std::make_unique<Estimate>(*this);
}

SessionOpening HilBench::open_session(double timeout_s) {
  SessionOpening result;
  ecu::HelloPacket hello;
  hello.fingerprint = settings_.fingerprint;
  const std::size_t n = encode(hello, ecu::PacketKind::hello, buffer_);
  std::array<std::byte, ecu::kMaxPacketSize> in{};
  const std::int64_t until = ecu_link::monotonic_ns() + std::llround(timeout_s * 1e9);
  for (std::int64_t now = ecu_link::monotonic_ns(); now < until; now = ecu_link::monotonic_ns()) {
    socket_.send_to(std::span<const std::byte>(buffer_.data(), n), settings_.ecu);
    const std::int64_t resend = std::min(until, now + 100'000'000);
    ecu_link::SocketAddress from;
    for (long got; (got = socket_.receive(in, resend, from)) != ecu_link::UdpSocket::kTimedOut;) {
      if (got < 0) continue;
      decode(std::span<const std::byte>(in.data(), static_cast<std::size_t>(got)), decoded_);
      if (decoded_.error != ecu::DecodeError::none || decoded_.kind != ecu::PacketKind::hello_answer ||
          !(from == settings_.ecu)) {
        ++figures_.bad_packets;
        continue;
      }
      result.answered = true;
      result.accepted = (decoded_.hello.flags & ecu::hello_flag::accepted) != 0;
      result.ecu = decoded_.hello.fingerprint;
      result.mismatch = describe_mismatch(settings_.fingerprint, result.ecu);
      if (result.mismatch.empty() && !result.accepted) result.mismatch = "the ECU refused the session";
      return result;
    }
  }
  return result;
}

HilBench::Received HilBench::receive_answer(std::uint32_t sequence, std::int64_t deadline_ns) noexcept {
  for (;;) {
    ecu_link::SocketAddress from;
    const long n = socket_.receive(buffer_, deadline_ns, from);
    if (n == ecu_link::UdpSocket::kTimedOut) return Received::timed_out;
    const std::int64_t now = ecu_link::monotonic_ns();
    if (n == ecu_link::UdpSocket::kFailed) {
      if (now >= deadline_ns) return Received::timed_out;
      continue;  // a signal: wait on
    }
    decode(std::span<const std::byte>(buffer_.data(), static_cast<std::size_t>(n)), decoded_);
    if (decoded_.error == ecu::DecodeError::none && decoded_.kind == ecu::PacketKind::hello_answer &&
        from == settings_.ecu)
      continue;  // the answer to a repeated hello of open_session()
    if (decoded_.error != ecu::DecodeError::none || !(from == settings_.ecu) ||
        decoded_.kind != ecu::PacketKind::command) {
      ++figures_.bad_packets;
      continue;
    }
    const ecu::CommandPacket& c = decoded_.command;
    if (c.flags & ecu::command_flag::watchdog) {
      ++figures_.watchdog_packets;
      if (cut_ && figures_.watchdog_reaction_ms < 0.0)
        figures_.watchdog_reaction_ms = static_cast<double>(now - last_send_ns_) * 1e-6;
      held_.damping = c.damping;  // the ECU's nominal damping takes over
      held_.fallback = true;
      held_.solver_iterations = 0;
      return Received::watchdog;
    }
    const bool known = c.sequence < answered_.size();
    if (c.sequence == sequence && sequence != kNoSequence) {
      if (known) answered_[c.sequence] = 1;
      figures_.round_trip_us.push_back(static_cast<double>(now - static_cast<std::int64_t>(c.send_clock_ns)) *
                                       1e-3);
      figures_.ecu_compute_us.push_back(static_cast<double>(c.compute_ns) * 1e-3);
      held_.damping = c.damping;
      held_.fallback = (c.flags & ecu::command_flag::fallback) != 0;
      held_.solver_iterations = c.solver_iterations;
      state_ = c.state;
      road_ = c.road;
      estimate_ok_ = (c.flags & ecu::command_flag::estimate_ok) != 0;
      return Received::answer;
    }
    if (known && c.sequence < sequence && answered_[c.sequence] == 0) {
      answered_[c.sequence] = 1;  // answered, but too late to be applied: a newer period is due
      ++figures_.late_packets;
      continue;
    }
    ++figures_.bad_packets;  // a duplicate, or a sequence never sent
  }
}

control::DampingCommand HilBench::exchange(const control::ControllerInput& input) noexcept {
  const std::uint32_t k = period_++;
  ++figures_.periods;
  const std::int64_t period_ns = std::llround(settings_.ts * 1e9);
  std::int64_t start = ecu_link::monotonic_ns();
  if (!settings_.lock_step) {
    if (k == 0) t0_ns_ = start;
    const std::int64_t due = t0_ns_ + static_cast<std::int64_t>(k) * period_ns;
    if (start < due) {
      ecu_link::sleep_until(due);
    } else if (start - due > period_ns) {
      ++figures_.bench_overruns;
    }
    start = due;
  }
  if (settings_.cut_link_at_s >= 0.0 && input.time >= settings_.cut_link_at_s) cut_ = true;
  if (cut_) {
    // Nothing is sent any more: what can still come is the watchdog's nominal command.
    const std::int64_t deadline =
        settings_.lock_step ? ecu_link::monotonic_ns() + std::llround(settings_.answer_timeout_s * 1e9)
                            : start + period_ns;
    if (!settings_.lock_step) {
      while (receive_answer(kNoSequence, deadline) != Received::timed_out) {
      }
    } else if (figures_.watchdog_reaction_ms < 0.0) {
      receive_answer(kNoSequence, deadline);  // returns with the watchdog's command or at the timeout
    }
    if (settings_.stop_ecu_at_end && static_cast<long>(period_) == settings_.periods) send_stop();
    return held_;
  }
  if (figures_.ecu_silent) return held_;

  ecu::MeasurementPacket m;
  m.sequence = k;
  m.time = input.time;
  m.y = *input.measurement;
  m.damping_in_force = damping_in_force_;
  m.speed_mps = input.speed_mps;
  last_send_ns_ = ecu_link::monotonic_ns();
  m.send_clock_ns = static_cast<std::uint64_t>(last_send_ns_);
  sent_ = k + 1;
  socket_.send_to(std::span<const std::byte>(buffer_.data(), encode(m, buffer_)), settings_.ecu);
  const std::int64_t deadline = settings_.lock_step
                                    ? last_send_ns_ + std::llround(settings_.answer_timeout_s * 1e9)
                                    : start + period_ns;
  Received r = Received::watchdog;
  while (r == Received::watchdog) r = receive_answer(k, deadline);
  if (r == Received::timed_out) {
    if (settings_.lock_step) {
      figures_.ecu_silent = true;
    } else {
      ++figures_.missed_deadlines;
    }
  }
  if (settings_.stop_ecu_at_end && static_cast<long>(period_) == settings_.periods) send_stop();
  return held_;
}

void HilBench::send_stop() noexcept {
  const std::size_t n = ecu::encode_stop(period_, buffer_);
  for (int i = 0; i < 3; ++i) socket_.send_to(std::span<const std::byte>(buffer_.data(), n), settings_.ecu);
}

const LinkFigures& HilBench::finish(double linger_s) {
  // The answers the ECU sent before it read the stop are still queued on the socket.
  const std::int64_t until = ecu_link::monotonic_ns() + std::llround(linger_s * 1e9);
  while (receive_answer(kNoSequence, until) != Received::timed_out) {
  }
  // Periods after a cut were never sent, so they cannot be lost.
  figures_.lost_packets = 0;
  figures_.sent_packets = sent_;
  for (std::size_t k = 0; k < answered_.size() && k < sent_; ++k) figures_.lost_packets += answered_[k] == 0;
  return figures_;
}

}  // namespace semiactive::hil
