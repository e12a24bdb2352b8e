/// `semiactive ecu --scenario S.toml --controller NAME --listen HOST:PORT`: the controller as a process
/// that answers measurement packets over UDP with damping commands (the layout: docs/realtime.md), paced by
/// the packets, with a watchdog that commands nominal damping when valid packets stop coming.
#include <atomic>
#include <csignal>
#include <iostream>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "semiactive/ecu/realtime.hpp"
#include "semiactive/ecu_link/ecu_server.hpp"
#include "semiactive/hil/scenario_control_unit.hpp"
#include "semiactive/hil/scenario_fingerprint.hpp"
#include "semiactive/io/ecu_counters_json.hpp"
#include "semiactive/metrics/simulation_log.hpp"

namespace semiactive::apps {
namespace {

struct EcuOptions {
  std::string scenario, controller, listen, peer, stats;
  int watchdog_periods = 3;
  double idle_exit_s = 0.0;
  bool no_realtime = false;
  int priority = 80;
};

std::atomic<bool> stop_requested{false};
extern "C" void request_stop(int) {
  stop_requested.store(true);
}

void run_ecu(const EcuOptions& o) {
  if (o.watchdog_periods < 1) throw std::invalid_argument("--watchdog-periods: must be >= 1");
  if (!(o.idle_exit_s >= 0.0)) throw std::invalid_argument("--idle-exit: must be >= 0 [s]");
  const sim::Scenario scenario = sim::load_scenario(o.scenario);
  const std::unique_ptr<ecu::ControlUnit> owner = hil::make_scenario_control_unit(scenario, o.controller);
  ecu::ControlUnit& unit = *owner;
  ecu_link::EcuServerSettings settings;
  settings.watchdog_periods = o.watchdog_periods;
  settings.idle_exit_s = o.idle_exit_s;
  settings.fingerprint = hil::scenario_link_fingerprint(scenario, o.controller);
  if (!o.peer.empty())
    settings.peer =
        ecu_link::SocketAddress::parse(o.peer.find(':') == std::string::npos ? o.peer + ":0" : o.peer);
  ecu_link::UdpSocket socket(ecu_link::SocketAddress::parse(o.listen));
  if (!o.no_realtime) {
    for (const std::string& w : ecu::enter_realtime(o.priority).warnings)
      std::cerr << "ecu: warning: " << w << '\n';
  }
  std::signal(SIGINT, request_stop);
  std::signal(SIGTERM, request_stop);
  ecu_link::EcuServer server(unit, socket, settings);
  std::cerr << "ecu: " << unit.controller_name() << " on " << scenario.name << ", Ts " << unit.ts() * 1e3
            << " ms, watchdog after " << o.watchdog_periods << " periods; listening on "
            << socket.local_address().to_string() << std::endl;
  server.run(stop_requested);
  const nlohmann::json report = {{"controller", std::string(unit.controller_name())},
                                 {"scenario", scenario.name},
                                 {"listen", socket.local_address().to_string()},
                                 {"counters", io::to_json(server.counters())}};
  std::cout << report.dump() << std::endl;  // first: a --stats that cannot be written loses nothing
  if (!o.stats.empty()) files::write_file_atomically(o.stats, report.dump(2));
}

}  // namespace

void register_ecu_command(CLI::App& app) {
  auto o = std::make_shared<EcuOptions>();
  CLI::App* cmd =
      app.add_subcommand("ecu", "Run a controller as an ECU answering measurement packets over UDP");
  cmd->add_option("--scenario", o->scenario,
                  "Scenario file: vehicle, measurement set, estimator, law settings")
      ->required();
  cmd->add_option("--controller", o->controller, "Controller name (see `semiactive list`)")->required();
  cmd->add_option("--listen", o->listen, "HOST:PORT to receive measurements on (e.g. 127.0.0.1:47100)")
      ->required();
  cmd->add_option("--peer", o->peer, "Only this sender (HOST or HOST:PORT); default: the first valid sender");
  cmd->add_option("--watchdog-periods", o->watchdog_periods,
                  "Periods without a valid packet before nominal damping")
      ->capture_default_str();
  cmd->add_option("--idle-exit", o->idle_exit_s, "Stop after this long without a valid packet [s] (0: never)")
      ->capture_default_str();
  cmd->add_option("--stats", o->stats, "Also write the counters (JSON) to this file");
  cmd->add_option("--priority", o->priority, "SCHED_FIFO priority (1..99)")->capture_default_str();
  cmd->add_flag("--no-realtime", o->no_realtime, "Do not ask for SCHED_FIFO and mlockall");
  cmd->callback([o] { run_ecu(*o); });
}

}  // namespace semiactive::apps
