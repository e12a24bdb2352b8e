// `semiactive ecu` and `semiactive hil` run as a user would, over 127.0.0.1, each bounded in time.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "semiactive/ecu/packet.hpp"
#include "semiactive/ecu_link/udp_socket.hpp"
#include "semiactive/io/vehicle_file.hpp"

extern char** environ;

namespace semiactive::testing {
namespace {

namespace fs = std::filesystem;

/// A command of the CLI run in the background, its output in a file; ended by its pid if still running.
class Background {
 public:
  Background(const std::vector<std::string>& arguments, fs::path log) : log_(std::move(log)) {
    std::vector<std::string> args = {SEMIACTIVE_CLI};
    args.insert(args.end(), arguments.begin(), arguments.end());
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, log_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    if (posix_spawn(&pid_, argv[0], &actions, nullptr, argv.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&actions);
  }
  ~Background() {
    if (pid_ > 0) finish(0.0);
  }
  std::string output() const {
    std::ifstream in(log_);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  /// Waits (at most `seconds`) until the output holds `text`.
  bool wait_for(const std::string& text, double seconds) const {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < end) {
      if (output().find(text) != std::string::npos) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }
  /// Exit code after at most `seconds`; then SIGTERM (-1 returned).
  int finish(double seconds) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    int status = 0;
    for (;;) {
      if (waitpid(pid_, &status, WNOHANG) == pid_) break;
      if (std::chrono::steady_clock::now() >= end) {
        kill(pid_, SIGTERM);
        waitpid(pid_, &status, 0);
        pid_ = -1;
        return -1;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    pid_ = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  bool started() const { return pid_ > 0; }

 private:
  fs::path log_;
  pid_t pid_ = -1;
};

/// A free UDP port of 127.0.0.1 (asked of the system, then released).
std::string free_address() {
  ecu_link::UdpSocket probe(ecu_link::SocketAddress::parse("127.0.0.1:0"));
  return probe.local_address().to_string();
}

/// Two seconds of the slides' bumps with the Kalman filter: short enough for every test run.
fs::path short_scenario(const fs::path& folder, const std::string& ts = "0.005",
                        const std::string& stem = "hil-bumps") {
  fs::create_directories(folder);
  const fs::path file = folder / (stem + ".toml");
  std::ofstream(file)
      << "[scenario]\nname = \"hil-bumps\"\nvehicle = \""
      << (io::data_directory() / "vehicles" / "sedan.toml").string()
      << "\"\nspeed_kmh = 72.0\nduration = 2.0\nstart_distance = 10.0\n"
         "[control]\nts = "
      << ts
      << "\nmeasurements = \"slides\"\nestimation = \"observer\"\n"
         "observer = \"kalman\"\n[plant]\nstep = 0.001\n"
         "[[road]]\ntype = \"bump\"\nstart = 20.0\nlength = 5.0\nheight = 0.05\ntracks = \"left\"\n";
  return file;
}

nlohmann::json read_json(const fs::path& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

/// An ECU serving `controller` on a free port of 127.0.0.1 (it stops by itself after 20 s without packets),
/// and the bench run against it.
struct EcuAndBench {
  fs::path dir;
  fs::path scenario;
  std::string address = free_address();
  std::unique_ptr<Background> ecu;

  EcuAndBench(const std::string& name, const std::string& controller,
              std::vector<std::string> ecu_options = {}, const std::string& ecu_ts = "0.005")
      : dir(fs::temp_directory_path() / name) {
    fs::remove_all(dir);
    scenario = short_scenario(dir);
    const fs::path ecu_scenario = ecu_ts == "0.005" ? scenario : short_scenario(dir, ecu_ts, "ecu-side");
    std::vector<std::string> args = {
        "ecu",      "--scenario", ecu_scenario.string(), "--controller", controller,
        "--listen", address,      "--idle-exit",         "20",           "--no-realtime"};
    args.insert(args.end(), ecu_options.begin(), ecu_options.end());
    ecu = std::make_unique<Background>(args, dir / "ecu.log");
  }
  bool ready() const { return ecu->started() && ecu->wait_for("listening", 30.0); }
  CliResult hil(const std::string& options) const {
    return run_cli("hil --scenario " + scenario.string() + " --ecu " + address + " --out " +
                   (dir / "hil").string() + " " + options);
  }
};

TEST(HilCommand, LockStepRunHasTheMetricsOfTheSimulation) {
  EcuAndBench pair("semiactive-hil-lockstep", "lpv-mpc");
  ASSERT_TRUE(pair.ready()) << pair.ecu->output();
  const CliResult hil = pair.hil("--lock-step --controller lpv-mpc");
  ASSERT_EQ(hil.exit_code, 0) << hil.output;
  EXPECT_EQ(pair.ecu->finish(10.0), 0) << pair.ecu->output();
  const fs::path& dir = pair.dir;
  const fs::path& scenario = pair.scenario;
  const CliResult sim = run_cli("simulate --scenario " + scenario.string() + " --controller lpv-mpc --out " +
                                (dir / "sim").string());
  ASSERT_EQ(sim.exit_code, 0) << sim.output;

  const nlohmann::json link = read_json(dir / "hil" / "hil.json");
  EXPECT_EQ(link["periods"], 400);
  EXPECT_EQ(link["missed_deadlines"], 0);
  EXPECT_EQ(link["lost_packets"], 0);
  EXPECT_EQ(link["answered"], 400);
  EXPECT_EQ(link["watchdog_packets"], 0);  // the stop came before the ECU's watchdog could notice silence
  for (const char* key :
       {"round_trip_us_p50", "round_trip_us_p99", "round_trip_us_p999", "round_trip_us_max"})
    EXPECT_GT(link[key].get<double>(), 0.0) << key;

  const nlohmann::json remote = read_json(dir / "hil" / "lpv-mpc.json")["metrics"];
  const nlohmann::json local = read_json(dir / "sim" / "lpv-mpc.json")["metrics"];
  ASSERT_FALSE(local.empty());
  for (const auto& [key, value] : local.items()) {
    if (key.rfind("controller_time", 0) == 0) continue;  // wall-clock times: the bench's is the round trip
    EXPECT_EQ(remote[key], value) << key;
  }
}

TEST(HilCommand, CuttingTheLinkBringsTheWatchdogsNominalDamping) {
  EcuAndBench pair("semiactive-hil-cut", "skyhook", {"--watchdog-periods", "4"});
  ASSERT_TRUE(pair.ready()) << pair.ecu->output();
  const CliResult hil = pair.hil("--lock-step --cut-link-at 0.999");
  ASSERT_EQ(hil.exit_code, 0) << hil.output;
  EXPECT_EQ(pair.ecu->finish(10.0), 0) << pair.ecu->output();
  const fs::path& dir = pair.dir;
  const Background& ecu = *pair.ecu;
  EXPECT_NE(ecu.output().find("watchdog"), std::string::npos) << ecu.output();
  const nlohmann::json link = read_json(dir / "hil" / "hil.json");
  EXPECT_EQ(link["watchdog_packets"], 1);
  EXPECT_EQ(link["lost_packets"], 0);
  EXPECT_EQ(link["answered"], 200);  // the periods before the cut
  // Not before four periods (20 ms) of silence; the watchdog's own time runs from the last valid packet.
  EXPECT_GE(link["watchdog_reaction_ms"].get<double>(), 20.0);
  EXPECT_LT(link["watchdog_reaction_ms"].get<double>(), 2000.0);
  // From the cut on, the car runs on the nominal damping the watchdog commanded.
  std::ifstream csv(dir / "hil" / "ecu.csv");
  std::string line;
  std::getline(csv, line);
  std::vector<std::string> header;
  for (std::stringstream h(line); std::getline(h, line, ',');) header.push_back(line);
  const auto column = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  const std::size_t time = column("time"), command = column("command_fl");
  ASSERT_LT(command, header.size());
  const double nominal =
      io::load_vehicle(io::data_directory() / "vehicles" / "sedan.toml").front.nominal_damping;
  int after_cut = 0;
  while (std::getline(csv, line)) {
    std::vector<double> row;
    for (std::stringstream r(line); std::getline(r, line, ',');) row.push_back(std::stod(line));
    if (row[time] < 1.001) continue;  // the cut is at period 200 (t = 1 s), the rows from 201 on
    ++after_cut;
    ASSERT_EQ(row[command], nominal) << "t = " << row[time];
  }
  EXPECT_EQ(after_cut, 199);
  const nlohmann::json ecu_report = nlohmann::json::parse(ecu.output().substr(ecu.output().find("{\"")));
  EXPECT_EQ(ecu_report["counters"]["watchdog_trips"], 1);
}

TEST(HilCommand, NoEcuListeningExitsTwoAndSaysNothingWasTested) {
  const fs::path dir = fs::temp_directory_path() / "semiactive-hil-no-ecu";
  fs::remove_all(dir);
  const fs::path scenario = short_scenario(dir);
  const CliResult hil = run_cli("hil --scenario " + scenario.string() + " --ecu " + free_address() +
                                " --out " + (dir / "hil").string() + " --no-realtime --answer-timeout 0.3");
  EXPECT_EQ(hil.exit_code, 2) << hil.output;
  EXPECT_NE(hil.output.find("never answered"), std::string::npos) << hil.output;
  EXPECT_FALSE(fs::exists(dir / "hil" / "hil.json"));
}

TEST(HilCommand, AnEcuOnAnotherControlPeriodIsRefusedBeforeTheRun) {
  EcuAndBench pair("semiactive-hil-other-ts", "skyhook", {}, "0.01");
  ASSERT_TRUE(pair.ready()) << pair.ecu->output();
  const CliResult hil = pair.hil("--lock-step");
  EXPECT_EQ(hil.exit_code, 1) << hil.output;
  EXPECT_NE(hil.output.find("Ts 0.005 s here, 0.01 s there"), std::string::npos) << hil.output;
  EXPECT_FALSE(fs::exists(pair.dir / "hil" / "hil.json"));
  EXPECT_TRUE(pair.ecu->wait_for("refused", 5.0)) << pair.ecu->output();
}

TEST(HilCommand, AnEcuRunningAnotherLawIsRefusedBeforeTheRun) {
  EcuAndBench pair("semiactive-hil-other-law", "skyhook");
  ASSERT_TRUE(pair.ready()) << pair.ecu->output();
  const CliResult hil = pair.hil("--lock-step --controller lpv-mpc");
  EXPECT_EQ(hil.exit_code, 1) << hil.output;
  EXPECT_NE(hil.output.find("law lpv-mpc here, skyhook there"), std::string::npos) << hil.output;
}

/// An ECU stand-in on 127.0.0.1 that opens any session and then answers only every other measurement.
class HalfDeafEcu {
 public:
  HalfDeafEcu() : thread_([this] { serve(); }) {}
  ~HalfDeafEcu() {
    stop_ = true;
    thread_.join();
  }
  std::string address() const { return socket_.local_address().to_string(); }

 private:
  void serve() {
    std::array<std::byte, ecu::kMaxPacketSize> in{}, out{};
    ecu::DecodedPacket d;
    while (!stop_) {
      ecu_link::SocketAddress from;
      const long n = socket_.receive(in, ecu_link::monotonic_ns() + 50'000'000, from);
      if (n < 0) continue;
      ecu::decode(std::span<const std::byte>(in.data(), static_cast<std::size_t>(n)), d);
      if (d.error != ecu::DecodeError::none) continue;
      if (d.kind == ecu::PacketKind::hello) {
        ecu::HelloPacket answer = d.hello;
        answer.flags = ecu::hello_flag::accepted;
        socket_.send_to(
            std::span<const std::byte>(out.data(), encode(answer, ecu::PacketKind::hello_answer, out)), from);
      } else if (d.kind == ecu::PacketKind::measurement && d.measurement.sequence % 2 == 0) {
        ecu::CommandPacket c;
        c.sequence = d.measurement.sequence;
        c.time = d.measurement.time;
        c.send_clock_ns = d.measurement.send_clock_ns;
        c.damping.setConstant(1500.0);
        socket_.send_to(std::span<const std::byte>(out.data(), encode(c, out)), from);
      }
    }
  }
  ecu_link::UdpSocket socket_{ecu_link::SocketAddress::parse("127.0.0.1:0")};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

TEST(HilCommand, LosingMoreThanMaxLostExitsTwoAfterWritingTheFigures) {
  const fs::path dir = fs::temp_directory_path() / "semiactive-hil-half-deaf";
  fs::remove_all(dir);
  const fs::path scenario = short_scenario(dir);
  HalfDeafEcu ecu;
  const CliResult hil = run_cli("hil --scenario " + scenario.string() + " --ecu " + ecu.address() +
                                " --out " + (dir / "hil").string() + " --no-realtime");
  EXPECT_EQ(hil.exit_code, 2) << hil.output;
  EXPECT_NE(hil.output.find("never answered"), std::string::npos) << hil.output;
  EXPECT_NE(hil.output.find("--max-lost"), std::string::npos) << hil.output;
  const nlohmann::json link = read_json(dir / "hil" / "hil.json");  // the figures say what happened
  EXPECT_EQ(link["lost_packets"], 200);
  // Allowed, it passes.
  const CliResult lenient = run_cli("hil --scenario " + scenario.string() + " --ecu " + ecu.address() +
                                    " --out " + (dir / "hil2").string() + " --no-realtime --max-lost 0.6");
  EXPECT_EQ(lenient.exit_code, 0) << lenient.output;
}

}  // namespace
}  // namespace semiactive::testing
