#include "semiactive/observer/design_settings.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace semiactive::observer {

std::string_view to_string(DesignMethod method) {
  return method == DesignMethod::lmi ? "lmi" : "riccati";
}

DesignMethod parse_design_method(std::string_view name) {
  if (name == "lmi") return DesignMethod::lmi;
  if (name == "riccati") return DesignMethod::riccati;
  throw std::invalid_argument("observer: unknown design method '" + std::string(name) +
                              "' (expected lmi or riccati)");
}

std::string_view to_string(DampingDesign design) {
  switch (design) {
    case DampingDesign::nominal:
      return "nominal";
    case DampingDesign::robust:
      return "robust";
    case DampingDesign::scheduled:
      return "scheduled";
  }
  return "?";
}

DampingDesign parse_damping_design(std::string_view name) {
  if (name == "nominal") return DampingDesign::nominal;
  if (name == "robust") return DampingDesign::robust;
  if (name == "scheduled") return DampingDesign::scheduled;
  throw std::invalid_argument("observer: unknown damping design '" + std::string(name) +
                              "' (expected nominal, robust or scheduled)");
}

std::string_view to_string(ScheduleKind kind) {
  return kind == ScheduleKind::affine ? "affine" : "multilinear";
}

ScheduleKind parse_schedule_kind(std::string_view name) {
  if (name == "affine") return ScheduleKind::affine;
  if (name == "multilinear") return ScheduleKind::multilinear;
  throw std::invalid_argument("observer: unknown gain schedule '" + std::string(name) +
                              "' (expected affine or multilinear)");
}

AugmentedVector default_state_scale() {
  AugmentedVector t;
  t << 0.01, 0.01, 0.01, 0.01, 0.01, 0.01, 0.01,  // z_s, theta, phi, z_us x4 [m, rad]
      0.1, 0.1, 0.1, 0.5, 0.5, 0.5, 0.5,          // their rates [m/s, rad/s]
      0.01, 0.01, 0.01, 0.01;                     // road [m]
  return t;
}

namespace {
void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("observer design: " + what);
}
}  // namespace

void DesignSettings::validate() const {
  require(std::isfinite(lambda) && lambda > 0.0 && lambda <= 1.0,
          "lambda must be in (0, 1], got " + std::to_string(lambda));
  require(std::isfinite(mu) && std::abs(mu) < 1.0, "mu must be in (-1, 1), got " + std::to_string(mu));
  require(std::isfinite(radius) && radius > 0.0, "radius must be > 0, got " + std::to_string(radius));
  require(std::abs(mu) + radius <= 1.0, "the disk (mu " + std::to_string(mu) + ", radius " +
                                            std::to_string(radius) +
                                            ") must lie inside the unit circle (|mu| + radius <= 1)");
  require(std::isfinite(noise_accel) && noise_accel > 0.0,
          "noise_accel must be > 0 [m/s^2], got " + std::to_string(noise_accel));
  require(std::isfinite(noise_position) && noise_position > 0.0,
          "noise_position must be > 0 [m], got " + std::to_string(noise_position));
  require(std::isfinite(riccati_weight) && riccati_weight > 0.0, "riccati_weight must be > 0");
  require(std::isfinite(lmi_margin) && lmi_margin >= 0.0, "lmi_margin must be >= 0");
  require(interior_samples >= 0, "interior_samples must be >= 0");
  require(state_scale.allFinite() && (state_scale.array() > 0.0).all(), "state_scale must be finite and > 0");
}

OutputVector noise_levels(const DesignSettings& settings) {
  OutputVector f;
  f << settings.noise_accel, settings.noise_accel, settings.noise_accel, settings.noise_accel,
      settings.noise_position, settings.noise_position, settings.noise_position, settings.noise_position;
  return f;
}

}  // namespace semiactive::observer
