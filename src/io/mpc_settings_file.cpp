#include "semiactive/io/mpc_settings_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace semiactive::io {

namespace {

[[noreturn]] void reject(TomlTable* t, std::string_view key, const std::string& reason) {
  if (t != nullptr) t->fail(key, reason);
  throw std::invalid_argument(std::string(key) + ": " + reason);
}

double positive(TomlTable* t, std::string_view key, double fallback) {
  const double v = t != nullptr ? t->number_or(key, fallback) : fallback;
  if (!(std::isfinite(v) && v > 0.0)) reject(t, key, "must be a finite number > 0, got " + std::to_string(v));
  return v;
}

double non_negative(TomlTable* t, std::string_view key, double fallback) {
  const double v = t != nullptr ? t->number_or(key, fallback) : fallback;
  if (!(std::isfinite(v) && v >= 0.0))
    reject(t, key, "must be a finite number >= 0, got " + std::to_string(v));
  return v;
}

int integer_in(TomlTable* t, std::string_view key, int fallback, int lo, int hi) {
  const std::int64_t v = t != nullptr ? t->integer_or(key, fallback) : fallback;
  if (v < lo || v > hi)
    reject(t, key,
           "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
               std::to_string(v));
  return static_cast<int>(v);
}

}  // namespace

control::MpcCostSettings read_mpc_cost_settings(TomlTable* t, const model::VehicleParameters& vehicle,
                                                std::string_view default_preset) {
  const std::string preset =
      t != nullptr ? t->string_or("tuning", std::string(default_preset)) : std::string(default_preset);
  control::MpcCostSettings s = [&] {
    try {
      return control::tuning_preset(preset, vehicle);
    } catch (const std::invalid_argument& e) {
      reject(t, "tuning", e.what());
    }
  }();
  s.horizon = integer_in(t, "horizon", s.horizon, 1, control::kMaxHorizon);
  s.input_blocks = integer_in(t, "input_blocks", std::min(s.input_blocks, s.horizon), 0, s.horizon);
  if (t != nullptr && t->has("acceleration_cost")) {
    const std::string cost = t->string_or("acceleration_cost", "integrated");
    if (cost == "integrated") {
      s.acceleration_cost = control::AccelerationCost::integrated;
    } else if (cost == "sampled") {
      s.acceleration_cost = control::AccelerationCost::sampled;
    } else {
      reject(t, "acceleration_cost",
             "must be \"integrated\" (mean square over the period) or \"sampled\" (at the period's start), "
             "got \"" +
                 cost + "\"");
    }
  }
  if (t != nullptr && t->has("comfort_weighting")) {
    const std::string w = t->string_or("comfort_weighting", "flat");
    if (w == "flat") {
      s.comfort_weighting = control::ComfortWeighting::flat;
    } else if (w == "wk") {
      s.comfort_weighting = control::ComfortWeighting::wk;
    } else {
      reject(t, "comfort_weighting",
             "must be \"flat\" (the heave acceleration) or \"wk\" (weighted by ISO 2631-1 W_k), got \"" + w +
                 "\"");
    }
  }
  if (t != nullptr && t->has("scheduling")) {
    const std::string k = t->string_or("scheduling", "frozen");
    if (k == "frozen") {
      s.scheduling = control::MpcScheduling::frozen;
    } else if (k == "predicted") {
      s.scheduling = control::MpcScheduling::predicted;
    } else {
      reject(t, "scheduling",
             "must be \"frozen\" (the authority now held over the horizon) or \"predicted\" (along the "
             "trajectory of the last plan), got \"" +
                 k + "\"");
    }
  }
  s.heave_acceleration_weight = non_negative(t, "heave_acceleration_weight", s.heave_acceleration_weight);
  s.roll_weight = non_negative(t, "roll_weight", s.roll_weight);
  s.heave_weight = non_negative(t, "heave_weight", s.heave_weight);
  s.pitch_weight = non_negative(t, "pitch_weight", s.pitch_weight);
  s.travel_weight = non_negative(t, "travel_weight", s.travel_weight);
  s.tyre_load_weight = non_negative(t, "tyre_load_weight", s.tyre_load_weight);
  s.heave_acceleration_max = positive(t, "heave_acceleration_max", s.heave_acceleration_max);
  s.roll_max = positive(t, "roll_max", s.roll_max);
  s.heave_max = positive(t, "heave_max", s.heave_max);
  s.pitch_max = positive(t, "pitch_max", s.pitch_max);
  s.travel_max = positive(t, "travel_max", s.travel_max);
  s.input_weight = positive(t, "input_weight", s.input_weight);
  if (t != nullptr && t->has("reference_damping")) {
    const double f = t->number_or("reference_damping", 0.0);
    if (!(std::isfinite(f) && f > 0.0 && f < 1.0))
      reject(
          t, "reference_damping",
          "must be a fraction of the damping range in (0, 1) (0: c_min, 1: c_max), got " + std::to_string(f));
    s.reference_damping = f;
  }
  s.max_deflection_rate = positive(t, "max_deflection_rate", s.max_deflection_rate);
  return s;
}

control::MpcSolverSettings read_mpc_solver_settings(TomlTable* t, BarrierWeightKeys barrier,
                                                    const control::MpcSolverSettings& defaults) {
  control::MpcSolverSettings s = defaults;
  if (barrier != BarrierWeightKeys::stagewise) s.relative_kappa = positive(t, "kappa", s.relative_kappa);
  if (barrier != BarrierWeightKeys::condensed)
    s.stagewise_kappa = positive(t, "stagewise_kappa", s.stagewise_kappa);
  s.newton_steps = integer_in(t, "newton_steps", s.newton_steps, 1, 100);
  s.gap_fraction = non_negative(t, "gap_fraction", s.gap_fraction);
  s.tolerance = positive(t, "tolerance", s.tolerance);
  s.step_limit = positive(t, "step_limit", s.step_limit);
  if (s.step_limit > 1.0)
    reject(
        t, "step_limit",
        "must lie in (0, 1] (a fraction of c_max - c_min per period), got " + std::to_string(s.step_limit));
  return s;
}

QpDumpSettings read_qp_dump_settings(TomlTable* t) {
  QpDumpSettings s;
  if (t == nullptr) return s;
  if (t->has("dump_steps")) {
    for (double v : t->numbers("dump_steps")) {
      if (!(v >= 0.0 && v == std::floor(v) && v < 1e12))
        t->fail("dump_steps", "must be a list of integers >= 0, got " + std::to_string(v));
      s.steps.push_back(static_cast<std::int64_t>(v));
    }
  }
  s.directory = t->string_or("dump_dir", s.directory);
  if (s.directory.empty()) t->fail("dump_dir", "must not be empty");
  return s;
}

}  // namespace semiactive::io
