#pragma once
// Designs shared by the observer tests (each LMI design takes about a second, so it is made once).
#include "semiactive/io/vehicle_file.hpp"
#include "semiactive/model/discretisation.hpp"
#include "semiactive/observer/observer_design.hpp"

namespace semiactive::testing {

inline const model::FullCarModel& sedan() {
  static const model::FullCarModel car(io::load_vehicle(io::data_directory() / "vehicles" / "sedan.toml"));
  return car;
}

inline observer::DesignSettings settings_for(model::MeasurementSet set, observer::DesignMethod method) {
  observer::DesignSettings s;
  s.lambda = observer::default_lambda(set);
  s.method = method;
  s.fallback = false;
  return s;
}

/// The default designs of the sedan, each made on first use: slides with lambda 1, production with 0.98.
inline const observer::ObserverGain& sedan_gain(model::MeasurementSet set, observer::DesignMethod method) {
  const auto design = [](model::MeasurementSet s, observer::DesignMethod m) {
    return observer::design_observer(sedan(), model::kDefaultSamplingPeriod, s, settings_for(s, m));
  };
  using model::MeasurementSet;
  using observer::DesignMethod;
  if (set == MeasurementSet::slides && method == DesignMethod::lmi) {
    static const observer::ObserverGain g = design(set, method);
    return g;
  }
  if (set == MeasurementSet::slides) {
    static const observer::ObserverGain g = design(set, method);
    return g;
  }
  if (method == DesignMethod::lmi) {
    static const observer::ObserverGain g = design(set, method);
    return g;
  }
  static const observer::ObserverGain g = design(set, method);
  return g;
}

}  // namespace semiactive::testing
