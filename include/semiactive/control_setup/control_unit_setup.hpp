#pragma once
/// The ECU's control unit a control setup describes: its car, period and sensors, the online estimator
/// and a law by name with the setup's [controllers.<name>] table.
#include <functional>
#include <memory>
#include <string_view>

#include "semiactive/control/damper_prediction.hpp"
#include "semiactive/control_setup/control_setup.hpp"
#include "semiactive/ecu/control_unit.hpp"
#include "semiactive/model/vehicle_parameters.hpp"
#include "semiactive/realtime_catalogue/realtime_laws.hpp"

namespace semiactive::control_setup {

/// A law by name, its context and its settings table (null: defaults); the real-time catalogue's
/// realtime_catalogue::make_realtime_controller, or the catalogue of every law a layer up.
using LawByName = std::function<std::unique_ptr<control::Controller>(
    std::string_view name, const realtime_catalogue::ControllerContext& context, io::TomlTable* settings)>;

/// The checks of the period a setup's unit runs: each measurement against the car's range; with an
/// observer, the divergence test with the sensors' noise levels (the observer design's where the sensors
/// are ideal). The simulator's loop and the C interface run the same.
ecu::PeriodChecks period_checks(const ControlSetup& setup);

/// The dampers the car has as a law's damper_model "plant" predicts them: the ER damper of the setup's
/// er_damper, else the vehicle's valve lag on the linear force law. The simulator's laws and the ECU's take
/// the same.
control::DamperPrediction plant_dampers(const ControlSetup& setup, const model::VehicleParameters& vehicle);

/// The unit for `vehicle` with the setup's estimator (make_online_estimator) and the law `controller`
/// built by `make_law`, told the speed `speed_mps` [m/s] at the start (0: unknown). Throws
/// std::invalid_argument when the setup asks for the true state (an ECU has only its measurements:
/// control.estimation must be "observer"), for an unknown law or a bad setting, and whatever the
/// observer's design or gain file throws.
std::unique_ptr<ecu::ControlUnit> make_control_unit(
    const ControlSetup& setup, const model::VehicleParameters& vehicle, std::string_view controller,
    double speed_mps, const LawByName& make_law = realtime_catalogue::make_realtime_controller);

}  // namespace semiactive::control_setup
