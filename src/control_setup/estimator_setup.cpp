#include "semiactive/control_setup/estimator_setup.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>

#include "semiactive/io/vehicle_file.hpp"
#include "semiactive/model/discretisation.hpp"
#include "semiactive/observer/design_analysis.hpp"
#include "semiactive/observer/extended_observer.hpp"
#include "semiactive/observer_design/gain_file.hpp"
#include "semiactive/observer_design/observer_design.hpp"

namespace semiactive::control_setup {

namespace {

/// Everything the design depends on, as text: the same setup run for several controllers (or in
/// several threads) designs its gain once. The lock also serialises CSDP, which is not thread-safe.
std::string design_key(const model::FullCarModel& car, const model::DiscreteModel& d,
                       const observer::DesignSettings& s) {
  const double ts = d.ts;
  const model::MeasurementSet set = d.measurements.set;
  std::ostringstream k;
  k.precision(17);
  const model::VehicleParameters& p = car.parameters();
  k << p.name << '|' << p.damper.c_min << '|' << p.damper.c_max << '|' << ts << '|' << model::to_string(set)
    << '|' << s.lambda << '|' << s.mu << '|' << s.radius << '|' << s.noise_accel << '|' << s.noise_position
    << '|' << observer::to_string(s.method) << '|' << observer::to_string(s.damping) << '|'
    << observer::to_string(s.schedule) << '|' << s.h2_at_vertices << '|' << s.interior_samples << '|'
    << s.fallback << '|' << s.riccati_weight << '|' << s.lmi_margin << '|' << s.state_scale.transpose();
  // The car's model, not only its name: two parameter files may share a name.
  k << '|' << d.Ad.sum() << '|' << d.B1d.sum() << '|' << d.B2d.sum() << '|' << d.measurements.C.sum() << '|'
    << d.measurements.D2.sum() << '|' << p.nominal_damping()[0] << '|' << p.nominal_damping()[2];
  return k.str();
}

/// A gain shipped in data/observers/ designed with exactly these settings for this car (the offline
/// design of `semiactive observer design`): the simulator then starts without the SDP (about a second
/// for the default nominal design, 3-5 minutes for the scheduled option). Matched on every design setting,
/// checked by the observer's constructor (measurement set, Ts, damping box, stability with this car's model).
std::optional<observer::ObserverGain> shipped_gain(const model::FullCarModel& car,
                                                   const model::DiscreteModel& d,
                                                   const observer::DesignSettings& s) {
  const std::filesystem::path folder = io::data_directory() / "observers";
  std::error_code error;
  if (!std::filesystem::is_directory(folder, error)) return std::nullopt;
  const auto same = [](double a, double b) { return std::abs(a - b) <= 1e-12 * std::max(1.0, std::abs(b)); };
  for (const auto& entry : std::filesystem::directory_iterator(folder, error)) {
    if (entry.path().extension() != ".json") continue;
    try {
      observer::ObserverGain g = observer::load_gain(entry.path());
      if (g.vehicle != car.parameters().name || g.set != d.measurements.set || !same(g.ts, d.ts) ||
          !same(g.lambda, s.lambda) || !same(g.mu, s.mu) || !same(g.radius, s.radius) ||
          !same(g.noise_accel, s.noise_accel) || !same(g.noise_position, s.noise_position) ||
          g.method != s.method || g.damping != s.damping ||
          (g.damping == observer::DampingDesign::scheduled && g.schedule != s.schedule) ||
          g.state_scale != s.state_scale)
        continue;
      observer::ExtendedObserver check(car, d, g);  // throws for another car's model
      return g;
    } catch (const std::exception&) {
      continue;  // not a usable match: design instead
    }
  }
  return std::nullopt;
}

/// A gain file is only valid for the vehicle (name and parameters), measurement set, sampling period and
/// damping range it was designed for; another one would run without a word and estimate two to three times
/// worse. Throws "file: control.observer_gain: gain file: reason".
void check_gain_matches(const ControlSetup& setup, const model::FullCarModel& car,
                        const observer::ObserverGain& g) {
  const std::string where =
      setup.file.string() + ": control.observer_gain: " + setup.observer_gain.string() + ": ";
  const model::VehicleParameters& p = car.parameters();
  if (g.vehicle != p.name)
    throw std::invalid_argument(where + "designed for vehicle '" + g.vehicle + "', the scenario's is '" +
                                p.name + "'");
  if (g.set != setup.measurements)
    throw std::invalid_argument(where + "designed for measurements '" + std::string(model::to_string(g.set)) +
                                "', the scenario has '" + std::string(model::to_string(setup.measurements)) +
                                "'");
  if (std::abs(g.ts - setup.ts) > 1e-12 * setup.ts) {
    std::ostringstream m;
    m << where << "designed for Ts = " << g.ts << " s, the scenario has control.ts = " << setup.ts << " s";
    throw std::invalid_argument(m.str());
  }
  const model::DiscreteModel discrete = model::discretise(car, setup.ts, setup.measurements);
  try {
    observer::ExtendedObserver check(car, discrete, g);  // damping box, filter gains, stability
  } catch (const std::exception& e) {
    throw std::invalid_argument(where + e.what());
  }
  // The same name with other parameters: the error poles with this car are not the file's.
  double radius = 0.0;
  for (const auto& z : observer::error_poles(observer::augment(discrete, g.lambda), g.L))
    radius = std::max(radius, std::abs(z));
  if (std::abs(radius - g.pole_radius) > 1e-6 * g.pole_radius) {
    std::ostringstream m;
    m << where << "designed for other parameters of vehicle '" << p.name << "' ("
      << setup.vehicle_file.string() << "): the error poles' radius is " << radius << " with this car, "
      << g.pole_radius << " in the file";
    throw std::invalid_argument(m.str());
  }
}

}  // namespace

observer::KalmanSettings kalman_settings(const ControlSetup& setup) {
  observer::KalmanSettings settings = setup.kalman;
  settings.lambda = setup.observer_design.lambda;
  settings.state_scale = setup.observer_design.state_scale;
  // The filter's R is the sensors' noise; ideal sensors get the design's default levels (R > 0).
  settings.noise_accel =
      setup.acceleration_noise > 0.0 ? setup.acceleration_noise : setup.observer_design.noise_accel;
  settings.noise_position =
      setup.position_noise > 0.0 ? setup.position_noise : setup.observer_design.noise_position;
  return settings;
}

observer::ObserverGain observer_gain(const ControlSetup& setup, const model::FullCarModel& car) {
  if (setup.observer == ObserverKind::kalman) {
    throw std::invalid_argument(setup.file.string() +
                                ": control.observer: \"kalman\" has no observer gain; the estimator must be "
                                "built with make_online_estimator");
  }
  if (!setup.observer_gain.empty()) {
    observer::ObserverGain gain = observer::load_gain(setup.observer_gain);
    check_gain_matches(setup, car, gain);
    return gain;
  }
  observer::DesignSettings settings = setup.observer_design;
  // Design for the sensors the setup has (their noise, when it has any).
  if (setup.acceleration_noise > 0.0) settings.noise_accel = setup.acceleration_noise;
  if (setup.position_noise > 0.0) settings.noise_position = setup.position_noise;
  static std::mutex mutex;
  static std::map<std::string, observer::ObserverGain> designed;
  const model::DiscreteModel discrete = model::discretise(car, setup.ts, setup.measurements);
  const std::string key = design_key(car, discrete, settings);
  const std::lock_guard<std::mutex> lock(mutex);
  const auto found = designed.find(key);
  if (found != designed.end()) return found->second;
  const std::optional<observer::ObserverGain> shipped = shipped_gain(car, discrete, settings);
  observer::ObserverGain gain = shipped ? *shipped : observer::design_observer(car, discrete, settings);
  designed.emplace(key, gain);
  return gain;
}

std::unique_ptr<observer::StateEstimator> make_online_estimator(const ControlSetup& setup,
                                                                const model::FullCarModel& car) {
  if (setup.estimation != Estimation::observer)
    throw std::invalid_argument(
        setup.file.string() +
        ": control.estimation: an online estimator estimates from the measurements, it "
        "needs \"observer\" (the setup asks for \"true-state\")");
  if (setup.observer == ObserverKind::kalman) {
    return std::make_unique<observer::KalmanEstimator>(
        car, model::discretise(car, setup.ts, setup.measurements), kalman_settings(setup));
  }
  return std::make_unique<observer::ObserverEstimator>(car, observer_gain(setup, car));
}

}  // namespace semiactive::control_setup
