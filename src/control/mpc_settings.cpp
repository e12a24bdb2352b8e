#include "semiactive/control/mpc_settings.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace semiactive::control {

MpcCostSettings tuning_preset(std::string_view name, const model::VehicleParameters& vehicle) {
  MpcCostSettings s;
  if (vehicle.damper.travel_limit > 0.0) s.travel_max = vehicle.damper.travel_limit;
  if (name == "slides") return s;
  // The three presets share a horizon of 40 periods (0.2 s) in 10 input blocks, as cheap to solve as
  // the slides' 10 periods, and the integrated comfort term with the attitude terms small; they differ
  // in the road-holding weight (dynamic tyre loads) and, for handling, the roll weight. Chosen from the
  // Pareto sweep of docs/tuning.md.
  s.horizon = 40;
  s.input_blocks = 10;
  s.roll_weight = 0.01;
  s.heave_weight = 0.01;
  if (name == "comfort") {
    s.tyre_load_weight = 0.0;
  } else if (name == "balanced") {
    s.tyre_load_weight = 0.3;
  } else if (name == "handling") {
    s.roll_weight = 1.0;
    s.heave_weight = 0.1;
    s.tyre_load_weight = 3.0;
  } else {
    throw std::invalid_argument("must be \"comfort\", \"balanced\", \"handling\" or \"slides\", got \"" +
                                std::string(name) + "\"");
  }
  return s;
}

void validate(const MpcCostSettings& s) {
  auto require = [](bool ok, const char* field) {
    if (!ok) throw std::invalid_argument(std::string("MPC settings: ") + field + " out of range");
  };
  require(s.horizon >= 1 && s.horizon <= kMaxHorizon, "horizon");
  require(s.input_blocks >= 0 && s.input_blocks <= s.horizon, "input_blocks (0..horizon)");
  require(s.heave_acceleration_weight >= 0.0 && s.roll_weight >= 0.0 && s.heave_weight >= 0.0 &&
              s.pitch_weight >= 0.0 && s.travel_weight >= 0.0 && s.tyre_load_weight >= 0.0,
          "weights (xi >= 0)");
  require(s.heave_acceleration_max > 0.0 && s.roll_max > 0.0 && s.heave_max > 0.0 && s.pitch_max > 0.0 &&
              s.travel_max > 0.0,
          "normalisation maxima (> 0)");
  require(s.input_weight > 0.0, "input_weight (> 0)");
  require(s.max_deflection_rate > 0.0, "max_deflection_rate (> 0)");
}

}  // namespace semiactive::control
