#include "semiactive/control/mpc_settings.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace semiactive::control {

MpcCostSettings tuning_preset(std::string_view name, const model::VehicleParameters& vehicle) {
  MpcCostSettings s;
  if (vehicle.damper.travel_limit > 0.0) s.travel_max = vehicle.damper.travel_limit;
  if (name == "slides") return s;
  // Every preset is scaled by the car it drives: comfort on the occupants' scale (the heave acceleration
  // over a fixed 2 m/s^2, about 0.2 g), road holding on the tyre's (the dynamic load over the static load of
  // each corner), the attitudes by the travel they take: heave, roll and pitch each normalised by the value
  // that moves a corner by a quarter of the suspension travel (travel / 4, travel / (4 half track),
  // travel / (2 wheelbase)). The damper is the plant's (valve lag, force law: key damper_model).
  const double quarter = 0.25 * s.travel_max;
  s.heave_max = quarter;
  s.roll_max = quarter / (0.5 * (vehicle.tf + vehicle.tr));
  s.pitch_max = quarter / (0.5 * vehicle.wheelbase());
  // A horizon of 60 periods (0.3 s: the rear wheels' road the front ones met lies inside it, 0.2 s at
  // 50 km/h) in 6 input blocks, scheduled along the last plan, and the integrated comfort term; the
  // presets differ in the road-holding and attitude weights and the reference damping (docs/tuning.md).
  s.horizon = 60;
  s.input_blocks = 6;
  s.scheduling = MpcScheduling::predicted;
  s.roll_weight = 0.1;
  s.heave_weight = 0.01;
  if (name == "comfort" || name == "balanced") {
    // About a reference a fifth up the damping range (softer than most cars' nominal) with a light input
    // weight that holds the damping there where the prediction sees nothing to gain, and a light roll
    // weight: measured best on the study's scenarios and road seeds (docs/mpc.md). balanced's road-holding
    // weight is the lightest that holds the wheels of the sedan, a compact and an SUV with their own valves
    // as well as SH-ADD does or better on both ISO roads (the SUV's class C within 0.3 %; at 0.03 its tyre
    // load was 2-4 % above SH-ADD's: docs/mpc.md, "Presets").
    s.roll_weight = 0.01;
    s.reference_damping = 0.2;
    s.input_weight = 0.003;
    s.tyre_load_weight = name == "comfort" ? 0.0 : 0.1;
  } else if (name == "handling") {
    s.roll_weight = 2.0;
    s.heave_weight = 0.1;
    s.tyre_load_weight = 1.0;
    s.input_weight = 0.01;
  } else if (name == "grip" || name == "firm") {
    // A firmer reference: half-way up the range, or near c_max, with an input weight that holds the
    // damping there where the prediction sees nothing to gain (the road it cannot see is held best by a
    // firm damper).
    s.tyre_load_weight = 0.03;
    s.reference_damping = name == "grip" ? 0.5 : 0.85;
    s.input_weight = name == "grip" ? 0.5 : 1.0;
  } else {
    throw std::invalid_argument(
        "must be \"comfort\", \"balanced\", \"handling\", \"grip\", \"firm\" or \"slides\", got \"" +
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
  require(s.reference_damping < 0.0 || (s.reference_damping > 0.0 && s.reference_damping < 1.0),
          "reference_damping (a fraction of the range in (0, 1), or < 0 for the nominal damping)");
  require(s.max_deflection_rate > 0.0, "max_deflection_rate (> 0)");
}

}  // namespace semiactive::control
