#pragma once
// Designs shared by the observer tests (each LMI design takes about a second, so it is made once).
#include "semiactive/io/vehicle_file.hpp"
#include "semiactive/model/discretisation.hpp"
#include "semiactive/observer/gain_file.hpp"
#include "semiactive/observer/observer_design.hpp"

namespace semiactive::testing {

inline const model::FullCarModel& sedan() {
  static const model::FullCarModel car(io::load_vehicle(io::data_directory() / "vehicles" / "sedan.toml"));
  return car;
}

/// The nominal design (the LMIs at c_nom only), which the older tests check.
inline observer::DesignSettings settings_for(model::MeasurementSet set, observer::DesignMethod method) {
  observer::DesignSettings s;
  s.lambda = observer::default_lambda(set);
  s.method = method;
  s.damping = observer::DampingDesign::nominal;
  s.radius = 0.6;  // the nominal design's disk (reach 0.95) the older figures are for
  s.fallback = false;
  return s;
}

/// The product's default: the gain-scheduled LMI design (every other setting at its default).
inline observer::DesignSettings scheduled_settings(model::MeasurementSet set) {
  observer::DesignSettings s;
  s.lambda = observer::default_lambda(set);
  s.fallback = false;
  return s;
}

/// The default scheduled design of the sedan for slides (lambda 1), made on first use (one SDP of
/// 927 variables: 1-2 minutes of CSDP on a loaded machine); for production (lambda 0.98) the shipped
/// file data/observers/sedan_production_lambda098.json, made by `semiactive observer design` with the
/// same defaults (checked by the same tests, saving a second solve).
inline const observer::ObserverGain& scheduled_gain(model::MeasurementSet set) {
  if (set == model::MeasurementSet::slides) {
    static const observer::ObserverGain g =
        observer::design_observer(sedan(), model::kDefaultSamplingPeriod, set, scheduled_settings(set));
    return g;
  }
  static const observer::ObserverGain g =
      observer::load_gain(io::data_directory() / "observers" / "sedan_production_lambda098.json");
  return g;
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
