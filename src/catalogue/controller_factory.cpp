#include "semiactive/catalogue/controller_factory.hpp"

#include <optional>
#include <stdexcept>
#include <string>

#include "semiactive/catalogue/replay_law.hpp"
#include "semiactive/io/mpc_settings_file.hpp"
#include "semiactive/optimal/optimal_mpc.hpp"

namespace semiactive::catalogue {

namespace {

constexpr std::string_view kOptimalMpc = "optimal-mpc";
constexpr std::string_view kReplay = "replay";

/// IPOPT is far slower per period than the real-time solvers, and with MUMPS it need not be re-entrant.
realtime_catalogue::ControllerInfo optimal_mpc_info() {
  return {std::string(kOptimalMpc),
          optimal::optimal_mpc_available()
              ? "forces as variables, bilinear dissipativity constraints, IPOPT (slow)"
              : "forces as variables, bilinear dissipativity constraints: unavailable, semiactive was built "
                "without IPOPT",
          1000.0, true};
}

/// optimal-mpc keeps the slides' horizon (IPOPT is far slower per variable than the real-time solvers).
std::unique_ptr<control::Controller> make_optimal(const realtime_catalogue::ControllerContext& c,
                                                  io::TomlTable* t) {
  optimal::OptimalMpcSettings s{
      .cost = io::read_mpc_cost_settings(t, c.car->parameters(), optimal::kOptimalMpcTuning)};
  if (s.cost.input_blocks != 0 && s.cost.input_blocks < s.cost.horizon) {
    const char* reason = "optimal-mpc has one move per period: input_blocks must be 0";
    if (t != nullptr) t->fail("input_blocks", reason);
    throw std::invalid_argument(reason);
  }
  optimal::read_optimal_mpc_settings(t, s);
  return optimal::make_optimal_mpc(*c.car, *c.discrete, s);
}

}  // namespace

std::unique_ptr<control::Controller> make_controller(std::string_view name,
                                                     const realtime_catalogue::ControllerContext& context,
                                                     io::TomlTable* settings) {
  if (name == kOptimalMpc) {
    auto controller = make_optimal(context, settings);
    if (settings != nullptr) settings->finish();
    return controller;
  }
  if (name == kReplay) return make_replay_law(context, settings);
  const std::vector<realtime_catalogue::ControllerInfo> realtime =
      realtime_catalogue::realtime_controller_catalogue();
  for (const realtime_catalogue::ControllerInfo& law : realtime)
    if (law.name == name) return realtime_catalogue::make_realtime_controller(name, context, settings);
  std::string known;
  for (const realtime_catalogue::ControllerInfo& law : controller_catalogue())
    known += (known.empty() ? "" : ", ") + law.name;
  throw std::invalid_argument("unknown controller '" + std::string(name) + "' (known: " + known + ")");
}

std::vector<realtime_catalogue::ControllerInfo> controller_catalogue() {
  std::vector<realtime_catalogue::ControllerInfo> list = realtime_catalogue::realtime_controller_catalogue();
  list.push_back(optimal_mpc_info());
  list.push_back(
      {std::string(kReplay), "plays the damping commands of a CSV file ([controllers.replay] file)"});
  return list;
}

std::optional<realtime_catalogue::ControllerInfo> find_controller(std::string_view name) {
  for (realtime_catalogue::ControllerInfo& law : controller_catalogue())
    if (law.name == name) return std::move(law);
  return std::nullopt;
}

}  // namespace semiactive::catalogue
