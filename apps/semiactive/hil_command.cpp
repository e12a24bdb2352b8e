/// `semiactive hil --scenario S.toml --ecu HOST:PORT --out DIR [--lock-step]`: the bench side of a
/// hardware-in-the-loop run. Simulates the scenario's car, sends its measurements to the ECU every Ts,
/// applies the commands that come back, and writes the usual log and metrics plus DIR/hil.json (the link's
/// figures). In real time the periods follow the clock; in lock-step each period waits for its answer.
#include <iostream>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "argument_checks.hpp"
#include "command_failure.hpp"
#include "commands.hpp"
#include "run_support.hpp"
#include "semiactive/ecu/realtime.hpp"
#include "semiactive/hil/hil_bench.hpp"
#include "semiactive/hil/scenario_fingerprint.hpp"
#include "semiactive/metrics/simulation_log.hpp"

namespace semiactive::apps {
namespace {

struct HilOptions {
  std::string scenario, ecu, out, controller = "ecu";
  bool lock_step = false, no_realtime = false, keep_ecu = false;
  bool law_named = false;  // --controller given: the ECU must run that law with the scenario's settings
  double answer_timeout_s = 2.0, cut_link_at_s = -1.0, max_lost = 0.01;
  int priority = 70;
};

void run_hil(const HilOptions& o) {
  if (!(o.answer_timeout_s > 0.0)) throw std::invalid_argument("--answer-timeout: must be > 0 [s]");
  if (!(o.max_lost >= 0.0 && o.max_lost <= 1.0))
    throw std::invalid_argument("--max-lost: must be a fraction of the periods in [0, 1] (0.01: 1 %)");
  check_output_folder(o.out, "--out");
  const sim::Scenario scenario = sim::load_scenario(o.scenario);
  hil::HilSettings settings;
  settings.ecu = ecu_link::SocketAddress::parse(o.ecu);
  settings.lock_step = o.lock_step;
  settings.ts = scenario.ts;
  settings.periods = scenario.steps();
  settings.answer_timeout_s = o.answer_timeout_s;
  settings.cut_link_at_s = o.cut_link_at_s;
  settings.stop_ecu_at_end = !o.keep_ecu;
  settings.fingerprint = hil::scenario_link_fingerprint(scenario, o.law_named ? o.controller : "");
  ecu::RealtimeResult realtime;
  if (!o.lock_step && !o.no_realtime) {
    realtime = ecu::enter_realtime(o.priority);
    for (const std::string& w : realtime.warnings) std::cerr << "hil: warning: " << w << '\n';
  }
  hil::HilBench bench(settings, model::DampingBounds::of(scenario.vehicle));
  const hil::SessionOpening session = bench.open_session(o.answer_timeout_s);
  if (!session.answered)
    throw CommandFailed(
        "hil: the ECU at " + settings.ecu.to_string() + " never answered (no answer to the hello in " +
        std::to_string(o.answer_timeout_s) +
        " s; is `semiactive ecu --listen` running there?): nothing was tested, nothing written");
  if (!session.mismatch.empty())
    throw std::runtime_error("hil: the ECU at " + settings.ecu.to_string() +
                             " runs another configuration than " + o.scenario + ": " + session.mismatch +
                             " (here: the bench, there: the ECU); nothing was run");
  sim::RunOptions options;
  options.checks = ecu::PeriodChecks::none();  // the period runs on the ECU; the bench adds the car
  options.estimator = [&bench](const sim::Scenario&, const model::FullCarModel&) {
    return bench.estimator();
  };
  options.controller = [&bench](const sim::Scenario&, const model::FullCarModel&,
                                const model::DiscreteModel&) { return bench.controller(); };
  std::cerr << "hil: " << scenario.name << " (" << scenario.duration_s << " s) against the ECU at "
            << settings.ecu.to_string() << (o.lock_step ? ", lock-step" : ", real time") << '\n';
  const std::filesystem::path out(o.out);
  const RunOutput run = run_and_save(scenario, o.controller, out, options);
  const hil::LinkFigures& figures = bench.finish(0.05);
  nlohmann::json hil = figures.to_json();
  hil["mode"] = o.lock_step ? "lock-step" : "real-time";
  hil["ts"] = scenario.ts;
  hil["ecu"] = settings.ecu.to_string();
  hil["scenario"] = scenario.name;
  hil["ecu_law"] = std::string(session.ecu.law_name());
  hil["max_lost"] = o.max_lost;
  hil["sched_fifo"] = realtime.fifo;
  hil["mlockall"] = realtime.locked;
  files::write_file_atomically(out / "hil.json", hil.dump(2));
  std::cout << "wrote " << run.csv.string() << ", " << run.json.string() << " and "
            << (out / "hil.json").string() << "\nperiods " << figures.periods << ", missed deadlines "
            << figures.missed_deadlines << ", lost " << figures.lost_packets << ", late "
            << figures.late_packets << ", round trip p50 " << hil["round_trip_us_p50"] << " us, p99.9 "
            << hil["round_trip_us_p999"] << " us, max " << hil["round_trip_us_max"] << " us\n";
  if (figures.ecu_silent)
    throw CommandFailed("hil: the ECU at " + settings.ecu.to_string() +
                        " stopped answering (no answer within " + std::to_string(o.answer_timeout_s) +
                        " s); the run after that held the last command: its figures are not the ECU's");
  const double lost = figures.sent_packets > 0 ? static_cast<double>(figures.lost_packets) /
                                                     static_cast<double>(figures.sent_packets)
                                               : 0.0;
  if (lost > o.max_lost)
    throw CommandFailed("hil: " + std::to_string(figures.lost_packets) + " of " +
                        std::to_string(figures.sent_packets) + " periods were never answered (" +
                        std::to_string(100.0 * lost) + " %, more than --max-lost " +
                        std::to_string(100.0 * o.max_lost) + " %): the run's figures are not the ECU's");
}

}  // namespace

void register_hil_command(CLI::App& app) {
  auto o = std::make_shared<HilOptions>();
  CLI::App* cmd = app.add_subcommand("hil", "Bench side: simulate a scenario's car against an ECU over UDP");
  cmd->add_option("--scenario", o->scenario, "Scenario file (the car, road and duration)")->required();
  cmd->add_option("--ecu", o->ecu, "HOST:PORT of the ECU (`semiactive ecu --listen`)")->required();
  cmd->add_option("--out", o->out, "Output folder: <controller>.csv/.json and hil.json")->required();
  cmd->add_flag("--lock-step", o->lock_step, "Wait for each answer instead of following the clock");
  cmd->add_option("--controller", o->controller,
                  "The ECU's law: names the log, records its settings, and the ECU must run it with them")
      ->capture_default_str()
      ->each([o](const std::string&) { o->law_named = true; });
  cmd->add_option("--answer-timeout", o->answer_timeout_s,
                  "Longest wait for the answer to the hello, and in lock-step for each answer [s]")
      ->capture_default_str();
  cmd->add_option("--cut-link-at", o->cut_link_at_s,
                  "Stop sending at this time of the run [s] and measure the ECU watchdog's reaction");
  cmd->add_option("--max-lost", o->max_lost,
                  "Exit 2 when more than this fraction of the periods is never answered (0.01: 1 %)")
      ->capture_default_str();
  cmd->add_flag("--keep-ecu", o->keep_ecu, "Do not send the ECU the stop packet at the end");
  cmd->add_option("--priority", o->priority, "SCHED_FIFO priority in real time (1..99)")
      ->capture_default_str();
  cmd->add_flag("--no-realtime", o->no_realtime, "Do not ask for SCHED_FIFO and mlockall");
  cmd->callback([o] { run_hil(*o); });
}

}  // namespace semiactive::apps
