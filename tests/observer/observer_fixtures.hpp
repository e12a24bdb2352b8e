#pragma once
// Designs shared by the observer tests (each LMI design takes about a second, so it is made once).
#include <filesystem>

#include "semiactive/io/vehicle_file.hpp"
#include "semiactive/model/discretisation.hpp"
#include "semiactive/observer_design/gain_file.hpp"
#include "semiactive/observer_design/observer_design.hpp"

namespace semiactive::testing {

/// Why a test of the LMI design is skipped in a build without CSDP (observer_design::lmi_design_available()).
inline constexpr const char* kWithoutCsdp =
    "semiactive was built without CSDP: the LMI design is unavailable";

inline const model::FullCarModel& sedan() {
  static const model::FullCarModel car(io::load_vehicle(io::data_directory() / "vehicles" / "sedan.toml"));
  return car;
}

/// The nominal design (the LMIs at c_nom only), the product's default, with every setting spelled out
/// (the disk (0.35, 0.6), reach 0.95) so that the tests do not follow a change of the defaults silently.
inline observer::DesignSettings settings_for(model::MeasurementSet set, observer::DesignMethod method) {
  observer::DesignSettings s;
  s.lambda = observer::default_lambda(set);
  s.method = method;
  s.damping = observer::DampingDesign::nominal;
  s.mu = 0.35;
  s.radius = 0.6;
  s.fallback = false;
  return s;
}

/// The gain-scheduled LMI design (an option: `observer design --scheduled`) in the disk (0.35, 0.64) it
/// needs (infeasible in (0.35, 0.6)); every other setting at its default.
inline observer::DesignSettings scheduled_settings(model::MeasurementSet set) {
  observer::DesignSettings s;
  s.lambda = observer::default_lambda(set);
  s.damping = observer::DampingDesign::scheduled;
  s.schedule = observer::ScheduleKind::affine;
  s.mu = 0.35;
  s.radius = 0.64;
  s.fallback = false;
  return s;
}

/// The scheduled designs shipped in data/observers/ (`semiactive observer design --scheduled`, 1-5
/// minutes of CSDP each on a loaded machine, so the tests check the files instead of solving again;
/// GainSchedule.LmiResidualsArePositiveAtEveryVertex solves the slides SDP itself): slides with
/// lambda 1, production with lambda 0.98. Their settings are checked to be scheduled_settings(set).
inline const observer::ObserverGain& scheduled_gain(model::MeasurementSet set) {
  const std::filesystem::path folder = io::data_directory() / "observers";
  if (set == model::MeasurementSet::slides) {
    static const observer::ObserverGain g =
        observer_design::load_gain(folder / "sedan_slides_lambda1_scheduled.json");
    return g;
  }
  static const observer::ObserverGain g =
      observer_design::load_gain(folder / "sedan_production_lambda098_scheduled.json");
  return g;
}

/// The default designs of the sedan, each made on first use: slides with lambda 1, production with 0.98.
inline const observer::ObserverGain& sedan_gain(model::MeasurementSet set, observer::DesignMethod method) {
  const auto design = [](model::MeasurementSet s, observer::DesignMethod m) {
    return observer_design::design_observer(sedan(), model::kDefaultSamplingPeriod, s, settings_for(s, m));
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
