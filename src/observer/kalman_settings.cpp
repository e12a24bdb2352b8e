#include "semiactive/observer/kalman_settings.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace semiactive::observer {

namespace {
void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("Kalman observer: " + what);
}
std::string text(double v) {
  return std::to_string(v);
}
}  // namespace

void KalmanSettings::validate() const {
  require(std::isfinite(lambda) && lambda > 0.0 && lambda <= 1.0,
          "lambda must be in (0, 1], got " + text(lambda));
  require(std::isfinite(road_noise) && road_noise > 0.0, "road_noise must be > 0 m, got " + text(road_noise));
  require(std::isfinite(state_noise) && state_noise >= 0.0,
          "state_noise must be >= 0, got " + text(state_noise));
  require(std::isfinite(force_noise) && force_noise >= 0.0,
          "force_noise must be >= 0 N, got " + text(force_noise));
  require(std::isfinite(noise_accel) && noise_accel > 0.0,
          "noise_accel must be > 0 m/s^2, got " + text(noise_accel));
  require(std::isfinite(noise_position) && noise_position > 0.0,
          "noise_position must be > 0 m, got " + text(noise_position));
  require(std::isfinite(initial_spread) && initial_spread > 0.0,
          "initial_spread must be > 0, got " + text(initial_spread));
  require(state_scale.allFinite() && (state_scale.array() > 0.0).all(), "state_scale must be > 0 and finite");
}

OutputVector noise_levels(const KalmanSettings& settings) {
  OutputVector f;
  f.head<4>().setConstant(settings.noise_accel);
  f.tail<4>().setConstant(settings.noise_position);
  return f;
}

}  // namespace semiactive::observer
