#include "semiactive/observer_design/gain_source.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>

#include "semiactive/io/vehicle_file.hpp"
#include "semiactive/observer/design_analysis.hpp"
#include "semiactive/observer/extended_observer.hpp"
#include "semiactive/observer_design/gain_file.hpp"
#include "semiactive/observer_design/observer_design.hpp"

namespace semiactive::observer_design {

// The design works on the online observer's model, gains and settings throughout.
using namespace observer;

namespace {

/// A gain file is only valid for the vehicle (name and parameters), measurement set, sampling period and
/// damping range it was designed for; another one would run without a word and estimate far worse. Throws
/// "origin: gain file: reason".
void check_gain_matches(const GainRequest& request, const model::FullCarModel& car,
                        const model::DiscreteModel& discrete, const ObserverGain& g) {
  const std::string where = request.origin + ": " + request.file.string() + ": ";
  const model::VehicleParameters& p = car.parameters();
  if (g.vehicle != p.name)
    throw std::invalid_argument(where + "designed for vehicle '" + g.vehicle + "', the scenario's is '" +
                                p.name + "'");
  if (g.set != discrete.measurements.set)
    throw std::invalid_argument(where + "designed for measurements '" + std::string(model::to_string(g.set)) +
                                "', the scenario has '" +
                                std::string(model::to_string(discrete.measurements.set)) + "'");
  if (std::abs(g.ts - discrete.ts) > 1e-12 * discrete.ts) {
    std::ostringstream m;
    m << where << "designed for Ts = " << g.ts << " s, the scenario has control.ts = " << discrete.ts << " s";
    throw std::invalid_argument(m.str());
  }
  try {
    ExtendedObserver check(car, discrete, g);  // damping box, filter gains, stability
  } catch (const std::exception& e) {
    throw std::invalid_argument(where + e.what());
  }
  // The same name with other parameters: the error poles with this car are not the file's.
  double radius = 0.0;
  for (const auto& z : error_poles(augment(discrete, g.lambda), g.L)) radius = std::max(radius, std::abs(z));
  if (std::abs(radius - g.pole_radius) > 1e-6 * g.pole_radius) {
    std::ostringstream m;
    m << where << "designed for other parameters of vehicle '" << p.name << "' ("
      << request.vehicle_file.string() << "): the error poles' radius is " << radius << " with this car, "
      << g.pole_radius << " in the file";
    throw std::invalid_argument(m.str());
  }
}

/// Everything the design depends on, as text: the same setup run for several controllers (or in
/// several threads) designs its gain once. The lock also serialises CSDP, which is not thread-safe.
std::string design_key(const model::FullCarModel& car, const model::DiscreteModel& d,
                       const DesignSettings& s) {
  const double ts = d.ts;
  const model::MeasurementSet set = d.measurements.set;
  std::ostringstream k;
  k.precision(17);
  const model::VehicleParameters& p = car.parameters();
  k << p.name << '|' << p.damper.c_min << '|' << p.damper.c_max << '|' << ts << '|' << model::to_string(set)
    << '|' << s.lambda << '|' << s.mu << '|' << s.radius << '|' << s.noise_accel << '|' << s.noise_position
    << '|' << to_string(s.method) << '|' << to_string(s.damping) << '|' << to_string(s.schedule) << '|'
    << s.h2_at_vertices << '|' << s.interior_samples << '|' << s.fallback << '|' << s.riccati_weight << '|'
    << s.lmi_margin << '|' << s.state_scale.transpose();
  // The car's model, not only its name: two parameter files may share a name.
  k << '|' << d.Ad.sum() << '|' << d.B1d.sum() << '|' << d.B2d.sum() << '|' << d.measurements.C.sum() << '|'
    << d.measurements.D2.sum() << '|' << p.nominal_damping()[0] << '|' << p.nominal_damping()[2];
  return k.str();
}

/// A gain shipped in data/observers/ designed with exactly these settings for this car (the offline
/// design of `semiactive observer design`): the simulator then starts without the SDP (the scheduled
/// option's takes minutes). Matched on every design setting,
/// checked by the observer's constructor (measurement set, Ts, damping box, stability with this car's model).
std::optional<ObserverGain> shipped_gain(const model::FullCarModel& car, const model::DiscreteModel& d,
                                         const DesignSettings& s) {
  const std::filesystem::path folder = io::data_directory() / "observers";
  std::error_code error;
  if (!std::filesystem::is_directory(folder, error)) return std::nullopt;
  const auto same = [](double a, double b) { return std::abs(a - b) <= 1e-12 * std::max(1.0, std::abs(b)); };
  for (const auto& entry : std::filesystem::directory_iterator(folder, error)) {
    if (entry.path().extension() != ".json") continue;
    try {
      ObserverGain g = load_gain(entry.path());
      if (g.vehicle != car.parameters().name || g.set != d.measurements.set || !same(g.ts, d.ts) ||
          !same(g.lambda, s.lambda) || !same(g.mu, s.mu) || !same(g.radius, s.radius) ||
          !same(g.noise_accel, s.noise_accel) || !same(g.noise_position, s.noise_position) ||
          g.method != s.method || g.damping != s.damping ||
          (g.damping == DampingDesign::scheduled && g.schedule != s.schedule) ||
          g.state_scale != s.state_scale)
        continue;
      ExtendedObserver check(car, d, g);  // throws for another car's model
      return g;
    } catch (const std::exception&) {
      continue;  // not a usable match: design instead
    }
  }
  return std::nullopt;
}

/// The gain of these design settings for this car: designed once per process (every later call with the
/// same key returns that gain), taken from data/observers/ when a shipped gain matches, else designed now.
ObserverGain designed_gain(const model::FullCarModel& car, const model::DiscreteModel& discrete,
                           const DesignSettings& settings) {
  static std::mutex mutex;
  static std::map<std::string, ObserverGain> designed;
  const std::string key = design_key(car, discrete, settings);
  const std::lock_guard<std::mutex> lock(mutex);
  const auto found = designed.find(key);
  if (found != designed.end()) return found->second;
  const std::optional<ObserverGain> shipped = shipped_gain(car, discrete, settings);
  ObserverGain gain = shipped ? *shipped : design_observer(car, discrete, settings);
  designed.emplace(key, gain);
  return gain;
}

}  // namespace

ObserverGain observer_gain_for(const GainRequest& request, const model::FullCarModel& car,
                               const model::DiscreteModel& discrete) {
  if (request.file.empty()) return designed_gain(car, discrete, request.design);
  ObserverGain gain = load_gain(request.file);
  check_gain_matches(request, car, discrete, gain);
  return gain;
}

}  // namespace semiactive::observer_design
