#include "semiactive/realtime_catalogue/realtime_laws.hpp"

#include <cmath>
#include <cstdio>
#include <functional>
#include <stdexcept>
#include <string>

#include "semiactive/control/classic_laws.hpp"
#include "semiactive/control/clipped_mpc.hpp"
#include "semiactive/control/lpv_mpc.hpp"
#include "semiactive/control/nonlinear_mpc.hpp"
#include "semiactive/io/mpc_settings_file.hpp"
#include "semiactive/io/qp_dump_recorder.hpp"

namespace semiactive::realtime_catalogue {

using control::Controller;
using control::GroundhookSettings;
using control::HybridSettings;
using control::LpvMpcMethod;
using control::LpvMpcSettings;
using control::make_add;
using control::make_clipped_mpc;
using control::make_groundhook;
using control::make_hybrid;
using control::make_passive;
using control::make_sh_add;
using control::make_skyhook;
using control::MpcCostSettings;
using control::PassiveSettings;
using control::RoadPreviewKind;
using control::ShAddSettings;
using control::SkyhookSettings;

namespace {

// An MPC period solves a QP over the horizon: far costlier than a classic law's; nmpc's simulates and
// linearises the car over its horizon of stage-wise stages besides.
constexpr double kMpcRelativeCost = 20.0;
constexpr double kNmpcRelativeCost = 500.0;

using Factory = std::function<std::unique_ptr<Controller>(const ControllerContext&, io::TomlTable*)>;

/// Key `preview` of an MPC's table (`fallback` without the key); a look-ahead preview must reach over the
/// horizon at the run's speed.
RoadPreviewKind read_road_preview(io::TomlTable* t, const ControllerContext& c, int horizon,
                                  RoadPreviewKind fallback) {
  if (t == nullptr || !t->has("preview")) return fallback;
  const std::string kind = t->string_or("preview", "none");
  if (kind == "none") return RoadPreviewKind::none;
  if (kind == "wheelbase") return RoadPreviewKind::wheelbase;
  if (kind != "look-ahead")
    t->fail("preview", "must be \"none\", \"wheelbase\" or \"look-ahead\", got \"" + kind + "\"");
  if (!(c.preview_distance_m > 0.0))
    t->fail("preview",
            "\"look-ahead\" needs a road sensor: a [preview] table with a distance in the scenario");
  // The front wheels reach the last period's road (N - 1) Ts from now; the sensor saw it delay earlier.
  const double needed = c.speed_mps * ((horizon - 1) * c.discrete->ts + c.preview_delay_s);
  if (c.preview_distance_m < needed - 1e-9) {
    char text[256];
    std::snprintf(
        text, sizeof text,
        "\"look-ahead\" with horizon %d at %.3g m/s needs the sensor to see %.3g m ahead of the front "
        "axle (v ((N - 1) Ts + delay)); its columns reach %.3g m ([preview] distance, less half a "
        "period's travel with resampling = \"mean\")",
        horizon, c.speed_mps, needed, c.preview_distance_m);
    t->fail("preview", text);
  }
  return RoadPreviewKind::look_ahead;
}

/// Key `preview_noise` of a previewing law's table [m]: the sensor's noise its profile is smoothed for
/// (`fallback` without the key).
double read_preview_noise(io::TomlTable* t, double fallback) {
  const double noise = t != nullptr ? t->number_or("preview_noise", fallback) : fallback;
  if (!(std::isfinite(noise) && noise >= 0.0)) {
    const std::string reason =
        "must be a finite number >= 0 (the road sensor's noise [m]), got " + std::to_string(noise);
    if (t != nullptr) t->fail("preview_noise", reason);
    throw std::invalid_argument("preview_noise: " + reason);
  }
  return noise;
}

/// Key `preview_offset_time` of a previewing law's table [s]: the time constant of the look-ahead profile's
/// level (control/road_over_horizon.hpp).
double read_preview_offset_time(io::TomlTable* t, double fallback) {
  const double time = t != nullptr ? t->number_or("preview_offset_time", fallback) : fallback;
  if (!(std::isfinite(time) && time >= 0.0)) {
    const std::string reason =
        "must be a finite number >= 0 (the time constant of the previewed road's level [s]), got " +
        std::to_string(time);
    if (t != nullptr) t->fail("preview_offset_time", reason);
    throw std::invalid_argument("preview_offset_time: " + reason);
  }
  return time;
}

/// Key `damper_model` of an MPC table: the damper the law predicts. "plant" (the default) is the car's own
/// (ControllerContext::damper); "er" needs the car to have the ER damper, whose coefficients only a
/// scenario's plant gives.
control::DamperPrediction read_damper_model(io::TomlTable* t, const ControllerContext& c) {
  const model::VehicleParameters& vehicle = c.car->parameters();
  const control::DamperPrediction plant =
      c.damper ? *c.damper : control::damper_prediction("lagged", vehicle, model::ErDamperLaw{});
  const std::string name = t != nullptr ? t->string_or("damper_model", "plant") : "plant";
  if (name == "plant") return plant;
  if (name == "er" && plant.law != control::DamperForceLaw::er)
    t->fail(
        "damper_model",
        "\"er\" predicts the ER damper of the plant, and this car has none (a scenario's [plant] damper = "
        "\"er\" gives it and its coefficients); use \"plant\", \"lagged\" or \"ideal\"");
  try {
    return control::damper_prediction(name, vehicle, plant.er);
  } catch (const std::invalid_argument& e) {
    t->fail("damper_model", std::string(e.what()) + " or \"plant\"");
  }
}

/// The W_k-weighted cost is made for control periods up to kMaxWkPeriod.
void check_comfort_weighting(io::TomlTable* t, const ControllerContext& c, const MpcCostSettings& cost) {
  if (cost.comfort_weighting != control::ComfortWeighting::wk || c.discrete->ts <= control::kMaxWkPeriod)
    return;
  const std::string reason = "\"wk\" is made for control periods up to " +
                             std::to_string(control::kMaxWkPeriod) +
                             " s (the W_k filter's corners lie at 2.4 to "
                             "12.5 Hz); control.ts is " +
                             std::to_string(c.discrete->ts) + " s: use \"flat\"";
  if (t != nullptr) t->fail("comfort_weighting", reason);
  throw std::invalid_argument("comfort_weighting: " + reason);
}

struct Entry {
  ControllerInfo info;
  Factory make;
};

double setting(io::TomlTable* t, std::string_view key, double fallback) {
  return t != nullptr ? t->number_or(key, fallback) : fallback;
}

void require_range(io::TomlTable* t, std::string_view key, double value, double lo, double hi) {
  if (value < lo || value > hi) {
    const std::string reason = "must lie in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    if (t != nullptr) t->fail(key, reason);
    throw std::invalid_argument(std::string(key) + ": " + reason);
  }
}

/// Skyhook and Groundhook: two-state or continuous, with their damping coefficient (key `key`) and epsilon.
template <class Settings>
Factory hook_law(bool continuous, const char* key, double Settings::*damping,
                 std::unique_ptr<Controller> (*make)(const model::FullCarModel&, Settings)) {
  return [=](const ControllerContext& c, io::TomlTable* t) {
    Settings s;
    s.continuous = continuous;
    s.*damping = setting(t, key, s.*damping);
    s.epsilon = setting(t, "epsilon", s.epsilon);
    require_range(t, key, s.*damping, 0.0, 1e6);
    return make(*c.car, s);
  };
}

/// Hybrid and SH-ADD: one setting, alpha, in [0, max_alpha].
template <class Settings>
Factory alpha_law(double max_alpha,
                  std::unique_ptr<Controller> (*make)(const model::FullCarModel&, Settings)) {
  return [=](const ControllerContext& c, io::TomlTable* t) {
    Settings s;
    s.alpha = setting(t, "alpha", s.alpha);
    require_range(t, "alpha", s.alpha, 0.0, max_alpha);
    return make(*c.car, s);
  };
}

/// The classic laws: the passive levels, Skyhook, Groundhook, their hybrid, ADD and SH-ADD.
void add_classic_laws(std::vector<Entry>& e) {
  auto passive = [](PassiveSettings::Level level) {
    return [level](const ControllerContext& c, io::TomlTable*) { return make_passive(*c.car, {level}); };
  };
  e.push_back(
      {{"passive", "constant nominal damping (the passive car)"}, passive(PassiveSettings::Level::nominal)});
  e.push_back({{"soft", "constant c_min"}, passive(PassiveSettings::Level::soft)});
  e.push_back({{"hard", "constant c_max"}, passive(PassiveSettings::Level::hard)});
  const auto skyhook = [](bool continuous) {
    return hook_law(continuous, "sky_damping", &SkyhookSettings::sky_damping, make_skyhook);
  };
  e.push_back({{"skyhook", "two-state Skyhook (Karnopp 1974)"}, skyhook(false)});
  e.push_back(
      {{"skyhook-continuous", "continuous Skyhook, c = c_sky z_s_dot / z_def_dot clamped"}, skyhook(true)});
  const auto groundhook = [](bool continuous) {
    return hook_law(continuous, "ground_damping", &GroundhookSettings::ground_damping, make_groundhook);
  };
  e.push_back({{"groundhook", "two-state Groundhook"}, groundhook(false)});
  e.push_back({{"groundhook-continuous", "continuous Groundhook"}, groundhook(true)});
  e.push_back(
      {{"hybrid", "hybrid Skyhook-Groundhook, weight alpha on Skyhook"}, alpha_law(1.0, make_hybrid)});
  e.push_back({{"add", "acceleration-driven damper (Savaresi 2005)"},
               [](const ControllerContext& c, io::TomlTable*) { return make_add(*c.car); }});
  e.push_back({{"sh-add", "mixed Skyhook-ADD (Savaresi 2007), crossover alpha [rad/s]"},
               alpha_law(1e4, make_sh_add)});
}

/// The MPC laws; keys and defaults in mpc_settings.hpp and lpv_mpc.hpp.
/// nmpc from its table: the law by name (nmpc_settings), the table's keys over it.
std::unique_ptr<Controller> make_nmpc(const ControllerContext& c, io::TomlTable* t) {
  control::NonlinearMpcSettings s = control::nmpc_settings(c.car->parameters());
  if (t != nullptr) {
    s.horizon = static_cast<int>(t->integer_or("horizon", s.horizon));
    s.substeps = static_cast<int>(t->integer_or("substeps", s.substeps));
    s.tyre_load_weight = t->number_or("tyre_load_weight", s.tyre_load_weight);
    s.step_limit = t->number_or("step_limit", s.step_limit);
    s.newton_steps = static_cast<int>(t->integer_or("newton_steps", s.newton_steps));
    s.kappa = t->number_or("kappa", s.kappa);
  }
  // The road of the period after the last one is read: N + 1 columns of the sensor.
  s.preview = read_road_preview(t, c, s.horizon + 1, s.preview);
  // nmpc smooths the profile for the noise the scenario's sensor states (docs/mpc.md: measured better).
  s.preview_noise = read_preview_noise(t, c.preview_noise_m);
  s.preview_offset_time = read_preview_offset_time(t, s.preview_offset_time);
  s.damper = read_damper_model(t, c);
  try {
    control::check(s);
  } catch (const std::invalid_argument& error) {
    const std::string what = error.what();
    const auto colon = what.find(':');
    if (t != nullptr && colon != std::string::npos) t->fail(what.substr(0, colon), what.substr(colon + 2));
    throw;
  }
  return control::make_nonlinear_mpc(*c.car, c.discrete->ts, s);
}

void add_mpc_laws(std::vector<Entry>& e) {
  auto lpv_mpc = [](bool accurate) {
    return [accurate](const ControllerContext& c, io::TomlTable* t) {
      // The law's settings by name, then the table's keys over them.
      LpvMpcSettings s = control::lpv_mpc_settings(c.car->parameters());
      s.cost = io::read_mpc_cost_settings(t, c.car->parameters(), control::kRealtimeMpcTuning);
      s.method = accurate ? LpvMpcMethod::accurate : LpvMpcMethod::condensed;
      if (t != nullptr && !accurate) {
        const std::string f = t->string_or("formulation", "condensed");
        if (f != "condensed" && f != "stagewise")
          t->fail("formulation", "must be \"condensed\" or \"stagewise\"");
        if (f == "stagewise") s.method = LpvMpcMethod::stagewise;
        // The two solvers scale their barrier weights differently: each key is one solver's.
        if (s.method == LpvMpcMethod::stagewise && t->has("kappa"))
          t->fail("kappa",
                  "is the condensed solver's barrier weight (relative to the mean diagonal of its scaled "
                  "Hessian); formulation = \"stagewise\" takes stagewise_kappa, FMPC's barrier weight in "
                  "its scaled objective units");
        if (s.method == LpvMpcMethod::condensed && t->has("stagewise_kappa"))
          t->fail("stagewise_kappa",
                  "is FMPC's barrier weight of formulation = \"stagewise\"; the condensed formulation "
                  "takes kappa");
      }
      s.preview = read_road_preview(t, c, s.cost.horizon, s.preview);
      s.solver.step_limit = control::default_step_limit(s.preview);
      s.solver = io::read_mpc_solver_settings(
          t,
          s.method == LpvMpcMethod::condensed   ? io::BarrierWeightKeys::condensed
          : s.method == LpvMpcMethod::stagewise ? io::BarrierWeightKeys::stagewise
                                                : io::BarrierWeightKeys::both,
          s.solver);
      io::QpDumpSettings dump = io::read_qp_dump_settings(t);
      // The profile smoothed for the sensor's stated noise, as nmpc's (class A: 58.3 % of the gap to the
      // limit against 56.5 % read as it is, docs/mpc.md).
      s.preview_noise = read_preview_noise(t, c.preview_noise_m);
      s.preview_offset_time = read_preview_offset_time(t, s.preview_offset_time);
      s.damper = read_damper_model(t, c);
      check_comfort_weighting(t, c, s.cost);
      try {
        auto law = std::make_unique<control::LpvMpc>(*c.car, *c.discrete, s);
        if (dump.steps.empty()) return std::unique_ptr<Controller>(std::move(law));
        return std::unique_ptr<Controller>(
            std::make_unique<io::QpDumpRecorder>(std::move(law), std::move(dump)));
      } catch (const std::invalid_argument& error) {
        if (t != nullptr && std::string_view(error.what()).starts_with("formulation"))
          t->fail("formulation", error.what());
        throw;
      }
    };
  };
  e.push_back(
      {{"lpv-mpc",
        "LPV MPC, real-time barrier Newton steps on the condensed QP (formulation \"stagewise\": FMPC "
        "real-time mode); the product's controller",
        kMpcRelativeCost},
       lpv_mpc(false)});
  e.push_back(
      {{"lpv-mpc-exact", "LPV MPC, the same QP solved to tolerance (FMPC accurate mode)", kMpcRelativeCost},
       lpv_mpc(true)});
  e.push_back({{"nmpc",
                "nonlinear MPC: one Gauss-Newton step a period (real-time iteration) on the car with its "
                "damper's lag and force law, FMPC on the stage-wise LQ problem",
                kNmpcRelativeCost},
               make_nmpc});
  e.push_back(
      {{"clipped-mpc", "analytical clipped MPC (Giorgetti 2006) on the LPV cost", kMpcRelativeCost},
       [](const ControllerContext& c, io::TomlTable* t) {
         const control::MpcCostSettings cost =
             io::read_mpc_cost_settings(t, c.car->parameters(), control::kRealtimeMpcTuning);
         // ClippedMpc freezes the authority over the horizon whatever the preset schedules; a table
         // that asks for the schedule along the plan is told so.
         if (t != nullptr && t->has("scheduling") && cost.scheduling != control::MpcScheduling::frozen)
           t->fail("scheduling", "clipped-mpc solves the frozen form in closed form: \"frozen\" only");
         return make_clipped_mpc(*c.car, *c.discrete, cost);
       }});
}

const std::vector<Entry>& registry() {
  static const std::vector<Entry> entries = [] {
    std::vector<Entry> e;
    add_classic_laws(e);
    add_mpc_laws(e);
    return e;
  }();
  return entries;
}

}  // namespace

std::unique_ptr<Controller> make_realtime_controller(std::string_view name, const ControllerContext& context,
                                                     io::TomlTable* settings) {
  for (const Entry& e : registry()) {
    if (e.info.name == name) {
      auto controller = e.make(context, settings);
      if (settings != nullptr) settings->finish();
      return controller;
    }
  }
  std::string known;
  for (const Entry& e : registry()) known += (known.empty() ? "" : ", ") + e.info.name;
  throw std::invalid_argument("unknown controller '" + std::string(name) + "' (the real-time laws: " + known +
                              ")");
}

std::vector<ControllerInfo> realtime_controller_catalogue() {
  std::vector<ControllerInfo> list;
  for (const Entry& e : registry()) list.push_back(e.info);
  return list;
}

}  // namespace semiactive::realtime_catalogue
