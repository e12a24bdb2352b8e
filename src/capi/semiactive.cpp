/// The C interface (include/semiactive/semiactive.h) over ecu::ControlUnit, built by the control setup's
/// reader with the real-time laws: no simulator and no IPOPT behind it. Every entry catches everything: no
/// exception crosses into C.
#include "semiactive/semiactive.h"

#include <cmath>
#include <cstring>
#include <exception>
#include <memory>
#include <new>
#include <optional>
#include <string>
#include <string_view>

#include "semiactive/control_setup/control_unit_setup.hpp"
#include "semiactive/io/toml_table.hpp"
#include "semiactive/io/vehicle_file.hpp"
#include "semiactive/observer/augmented_model.hpp"
#include "semiactive/realtime_catalogue/realtime_laws.hpp"

struct semiactive_controller {
  std::unique_ptr<semiactive::ecu::ControlUnit> unit;
  semiactive_measurements measurements = SEMIACTIVE_MEASUREMENTS_SLIDES;
};

namespace {

namespace control_setup = semiactive::control_setup;
namespace model = semiactive::model;
namespace fallback = semiactive::ecu::fallback;

static_assert(fallback::measurement == SEMIACTIVE_FALLBACK_MEASUREMENT &&
              fallback::estimator == SEMIACTIVE_FALLBACK_ESTIMATOR &&
              fallback::solver == SEMIACTIVE_FALLBACK_SOLVER);

// Fixed storage: recording an error in the step must not allocate.
thread_local char last_error[1024] = "";

semiactive_status fail(semiactive_status status, const char* text) noexcept {
  std::strncpy(last_error, text, sizeof(last_error) - 1);
  last_error[sizeof(last_error) - 1] = '\0';
  return status;
}

/// Runs a set-up function, turning its exceptions into a status and the error text.
template <class F>
semiactive_status guarded(const char* what, F&& f) noexcept {
  try {
    return f();
  } catch (const std::bad_alloc&) {
    return fail(SEMIACTIVE_INTERNAL_ERROR, "out of memory");
  } catch (const std::exception& e) {
    try {
      return fail(SEMIACTIVE_CONFIGURATION_ERROR, (std::string(what) + ": " + e.what()).c_str());
    } catch (...) {
      return fail(SEMIACTIVE_CONFIGURATION_ERROR, e.what());
    }
  } catch (...) {
    return fail(SEMIACTIVE_INTERNAL_ERROR, "unknown exception");
  }
}

semiactive_status adopt(const control_setup::ControlSetup& setup, const char* vehicle_file,
                        const char* controller, double speed_mps, semiactive_controller** out) {
  auto handle = std::make_unique<semiactive_controller>();
  handle->unit = control_setup::make_control_unit(setup, semiactive::io::load_vehicle(vehicle_file),
                                                  controller, speed_mps);
  handle->measurements = setup.measurements == model::MeasurementSet::production
                             ? SEMIACTIVE_MEASUREMENTS_PRODUCTION
                             : SEMIACTIVE_MEASUREMENTS_SLIDES;
  *out = handle.release();
  last_error[0] = '\0';
  return SEMIACTIVE_OK;
}

void write_nominal(const semiactive_controller* c, double* damping_out) noexcept {
  if (damping_out == nullptr) return;
  for (int i = 0; i < SEMIACTIVE_CORNERS; ++i) damping_out[i] = c ? c->unit->bounds().nominal(i) : 0.0;
}

}  // namespace

extern "C" {

const char* semiactive_last_error(void) {
  return last_error;
}

void semiactive_default_config(semiactive_config* config) {
  if (config == nullptr) return;
  *config = semiactive_config{};
  config->ts = 0.005;
  config->measurements = SEMIACTIVE_MEASUREMENTS_SLIDES;
  config->observer = SEMIACTIVE_OBSERVER_KALMAN;
}

semiactive_status semiactive_create(const char* vehicle_file, const char* settings_toml,
                                    const char* controller, semiactive_controller** out) {
  if (out == nullptr) return fail(SEMIACTIVE_INVALID_ARGUMENT, "semiactive_create: out is NULL");
  *out = nullptr;
  if (vehicle_file == nullptr)
    return fail(SEMIACTIVE_INVALID_ARGUMENT, "semiactive_create: vehicle_file is NULL");
  if (controller == nullptr)
    return fail(SEMIACTIVE_INVALID_ARGUMENT, "semiactive_create: controller is NULL");
  return guarded("semiactive_create", [&] {
    auto document = std::make_shared<toml::table>();
    if (settings_toml != nullptr && *settings_toml != '\0') {
      *document = semiactive::io::parse_toml_text(settings_toml, "settings text");
    }
    semiactive::io::TomlTable root(*document, "settings text", "");
    if (root.has("scenario"))
      root.fail("scenario", "not a setting (the vehicle is the vehicle_file argument)");
    double speed_kmh = 0.0;  // unknown until semiactive_set_speed
    if (root.has("speed_kmh")) {
      const toml::node* speed = document->get("speed_kmh");
      const std::optional<double> value = speed->value<double>();
      if (!value || !(*value >= 0.0)) root.fail("speed_kmh", "must be a number >= 0 [km/h]");
      speed_kmh = root.number("speed_kmh");
    }
    // An ECU estimates: "observer" unless the text says otherwise (and is then told why not).
    control_setup::ControlSetupReading reading;
    reading.estimation = control_setup::Estimation::observer;
    for (const auto& law : semiactive::realtime_catalogue::realtime_controller_catalogue())
      reading.laws.push_back(law.name);
    control_setup::ControlSetup setup = control_setup::read_control_setup(root, document, reading);
    root.finish();
    setup.vehicle_file = std::filesystem::absolute(vehicle_file);
    return adopt(setup, vehicle_file, controller, speed_kmh / 3.6, out);
  });
}

semiactive_status semiactive_create_from_config(const semiactive_config* config,
                                                semiactive_controller** out) {
  if (out == nullptr) return fail(SEMIACTIVE_INVALID_ARGUMENT, "semiactive_create_from_config: out is NULL");
  *out = nullptr;
  if (config == nullptr)
    return fail(SEMIACTIVE_INVALID_ARGUMENT, "semiactive_create_from_config: config is NULL");
  if (config->vehicle_file == nullptr)
    return fail(SEMIACTIVE_INVALID_ARGUMENT, "semiactive_create_from_config: config.vehicle_file is NULL");
  if (config->controller == nullptr)
    return fail(SEMIACTIVE_INVALID_ARGUMENT, "semiactive_create_from_config: config.controller is NULL");
  if (!(std::isfinite(config->ts) && config->ts > 0.0))
    return fail(SEMIACTIVE_INVALID_ARGUMENT, "semiactive_create_from_config: config.ts: must be > 0 [s]");
  if (!(std::isfinite(config->speed_mps) && config->speed_mps >= 0.0))
    return fail(SEMIACTIVE_INVALID_ARGUMENT,
                "semiactive_create_from_config: config.speed_mps: must be >= 0 [m/s]");
  if (!(config->acceleration_noise >= 0.0) || !(config->position_noise >= 0.0))
    return fail(SEMIACTIVE_INVALID_ARGUMENT,
                "semiactive_create_from_config: config noise levels must be >= 0");
  if (config->measurements != SEMIACTIVE_MEASUREMENTS_SLIDES &&
      config->measurements != SEMIACTIVE_MEASUREMENTS_PRODUCTION)
    return fail(SEMIACTIVE_INVALID_ARGUMENT,
                "semiactive_create_from_config: config.measurements: unknown set");
  if (config->observer != SEMIACTIVE_OBSERVER_KALMAN && config->observer != SEMIACTIVE_OBSERVER_GAIN)
    return fail(SEMIACTIVE_INVALID_ARGUMENT, "semiactive_create_from_config: config.observer: unknown kind");
  if (config->observer == SEMIACTIVE_OBSERVER_KALMAN && config->observer_gain_file != nullptr)
    return fail(SEMIACTIVE_INVALID_ARGUMENT,
                "semiactive_create_from_config: config.observer_gain_file: a gain file, not used by the "
                "Kalman filter");
  return guarded("semiactive_create_from_config", [&] {
    control_setup::ControlSetup setup;
    setup.file = "config";
    setup.vehicle_file = config->vehicle_file;
    setup.ts = config->ts;
    setup.measurements = config->measurements == SEMIACTIVE_MEASUREMENTS_PRODUCTION
                             ? model::MeasurementSet::production
                             : model::MeasurementSet::slides;
    setup.acceleration_noise = config->acceleration_noise;
    setup.position_noise = config->position_noise;
    setup.estimation = control_setup::Estimation::observer;
    setup.observer = config->observer == SEMIACTIVE_OBSERVER_GAIN ? control_setup::ObserverKind::gain
                                                                  : control_setup::ObserverKind::kalman;
    if (config->observer_gain_file != nullptr) setup.observer_gain = config->observer_gain_file;
    setup.observer_design.lambda = semiactive::observer::default_lambda(setup.measurements);
    if (config->controller_settings != nullptr) {
      toml::table law =
          semiactive::io::parse_toml_text(config->controller_settings, "config.controller_settings");
      setup.document = std::make_shared<const toml::table>(
          toml::table{{"controllers", toml::table{{config->controller, std::move(law)}}}});
    }
    return adopt(setup, config->vehicle_file, config->controller, config->speed_mps, out);
  });
}

semiactive_status semiactive_step_measured(semiactive_controller* c,
                                           const double measurement[SEMIACTIVE_MEASUREMENTS],
                                           const double damping_in_force[SEMIACTIVE_CORNERS], double time,
                                           double damping_out[SEMIACTIVE_CORNERS]) {
  if (c == nullptr || damping_out == nullptr || measurement == nullptr) {
    write_nominal(c, damping_out);
    return fail(SEMIACTIVE_INVALID_ARGUMENT,
                "semiactive_step: a NULL controller, measurement or damping_out");
  }
  if (!std::isfinite(time)) {
    write_nominal(c, damping_out);
    return fail(SEMIACTIVE_INVALID_ARGUMENT,
                "semiactive_step: time is not finite (nominal damping returned)");
  }
  const Eigen::Map<const model::MeasurementVector> y(measurement);
  const semiactive::control::DampingCommand& command =
      damping_in_force ? c->unit->step(y, Eigen::Map<const model::CornerVector>(damping_in_force), time)
                       : c->unit->step(y, time);
  for (int i = 0; i < SEMIACTIVE_CORNERS; ++i) damping_out[i] = command.damping(i);
  return command.fallback ? SEMIACTIVE_FALLBACK : SEMIACTIVE_OK;
}

semiactive_status semiactive_step(semiactive_controller* c, const double measurement[SEMIACTIVE_MEASUREMENTS],
                                  double time, double damping_out[SEMIACTIVE_CORNERS]) {
  return semiactive_step_measured(c, measurement, nullptr, time, damping_out);
}

semiactive_status semiactive_set_speed(semiactive_controller* c, double speed_mps) {
  if (c == nullptr) return fail(SEMIACTIVE_INVALID_ARGUMENT, "semiactive_set_speed: controller is NULL");
  if (!c->unit->set_speed(speed_mps))
    return fail(SEMIACTIVE_INVALID_ARGUMENT, "semiactive_set_speed: speed must be finite and >= 0 [m/s]");
  return SEMIACTIVE_OK;
}

semiactive_status semiactive_reset(semiactive_controller* c) {
  if (c == nullptr) return fail(SEMIACTIVE_INVALID_ARGUMENT, "semiactive_reset: controller is NULL");
  if (!c->unit->reset()) return fail(SEMIACTIVE_INTERNAL_ERROR, "semiactive_reset: the law's reset failed");
  return SEMIACTIVE_OK;
}

semiactive_status semiactive_get_estimate(const semiactive_controller* c, semiactive_estimate* out) {
  if (c == nullptr || out == nullptr)
    return fail(SEMIACTIVE_INVALID_ARGUMENT, "semiactive_get_estimate: a NULL argument");
  for (int i = 0; i < SEMIACTIVE_STATES; ++i) out->state[i] = c->unit->state()(i);
  for (int i = 0; i < SEMIACTIVE_CORNERS; ++i) out->road[i] = c->unit->road()(i);
  out->measurement_used = c->unit->estimate_ok() ? 1 : 0;
  return SEMIACTIVE_OK;
}

semiactive_status semiactive_get_status(const semiactive_controller* c, semiactive_step_status* out) {
  if (c == nullptr || out == nullptr)
    return fail(SEMIACTIVE_INVALID_ARGUMENT, "semiactive_get_status: a NULL argument");
  const semiactive::ecu::PeriodReport& last = c->unit->last_report();
  const semiactive::ecu::PeriodCounters& n = c->unit->counters();
  out->fallback = c->unit->last_command().fallback ? 1 : 0;
  // The unit's fallback bits are the header's (checked below).
  out->fallback_reasons = last.fallback;
  out->rejected_channels = last.measurement.missing + last.measurement.implausible;
  out->estimator_reset = last.estimator_reset ? 1 : 0;
  out->solver_iterations = c->unit->last_command().solver_iterations;
  out->steps = n.steps;
  out->fallback_steps = n.fallback_steps;
  out->measurement_fallbacks = n.measurement_fallbacks;
  out->estimator_fallbacks = n.estimator_fallbacks;
  out->solver_fallbacks = n.solver_fallbacks;
  out->missing_channels = n.missing_channels;
  out->implausible_channels = n.implausible_channels;
  out->estimator_resets = n.estimator_resets;
  out->clamped_corners = n.clamped_corners;
  return SEMIACTIVE_OK;
}

semiactive_status semiactive_get_info(const semiactive_controller* c, semiactive_info* out) {
  if (c == nullptr || out == nullptr)
    return fail(SEMIACTIVE_INVALID_ARGUMENT, "semiactive_get_info: a NULL argument");
  out->ts = c->unit->ts();
  out->c_min = c->unit->bounds().c_min;
  out->c_max = c->unit->bounds().c_max;
  for (int i = 0; i < SEMIACTIVE_CORNERS; ++i) out->nominal_damping[i] = c->unit->bounds().nominal(i);
  out->measurements = c->measurements;
  return SEMIACTIVE_OK;
}

void semiactive_destroy(semiactive_controller* c) {
  delete c;
}

}  // extern "C"
