#include "semiactive/sim/road_preview_sensor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace semiactive::sim {

namespace {

std::uint64_t splitmix64(std::uint64_t x) noexcept {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

/// A standard normal number that depends only on (seed, track, point): Box-Muller on two hashed uniforms.
double point_noise(std::uint64_t seed, int track, std::int64_t point) noexcept {
  const std::uint64_t key = splitmix64(seed ^ splitmix64(static_cast<std::uint64_t>(point) * 2 + track));
  const double u1 = (static_cast<double>(key >> 11) + 0.5) * 0x1.0p-53;
  const double u2 = (static_cast<double>(splitmix64(key) >> 11) + 0.5) * 0x1.0p-53;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

void require(bool ok, const char* key, const std::string& reason) {
  if (!ok) throw std::invalid_argument(std::string("preview.") + key + ": " + reason);
}

/// Half the window a column averages over [m]: half a period's travel with the mean resampling, else 0.
double half_travel_m(const RoadPreviewSettings& settings, double speed_mps, double ts) noexcept {
  return settings.resampling == PreviewResampling::mean ? 0.5 * speed_mps * ts : 0.0;
}

}  // namespace

double column_reach_m(const RoadPreviewSettings& settings, double speed_mps, double ts) noexcept {
  return settings.distance_m - half_travel_m(settings, speed_mps, ts);
}

RoadPreviewSensor::RoadPreviewSensor(const road::WheelRoad& road, const RoadPreviewSettings& settings,
                                     double ts, int periods)
    : road_(&road), s_(settings), ts_(ts), periods_(periods) {
  require(std::isfinite(s_.distance_m) && s_.distance_m > 0.0, "distance",
          "must be a finite number > 0 m, got " + std::to_string(s_.distance_m));
  require(std::isfinite(s_.noise_m) && s_.noise_m >= 0.0, "noise",
          "must be a finite number >= 0 m, got " + std::to_string(s_.noise_m));
  require(std::isfinite(s_.delay_s) && s_.delay_s >= 0.0, "delay",
          "must be a finite number >= 0 s, got " + std::to_string(s_.delay_s));
  require(std::isfinite(s_.spacing_m) && s_.spacing_m >= kMinPreviewSpacing && s_.spacing_m <= 1.0, "spacing",
          "must lie in [0.001, 1] m, got " + std::to_string(s_.spacing_m));
  if (!(ts > 0.0) || periods < 1) throw std::invalid_argument("road preview: ts > 0 and periods >= 1 needed");
  const double v = road.speed_mps();
  half_travel_m_ = half_travel_m(s_, v, ts);
  const double ahead = column_reach_m(s_, v, ts) - v * s_.delay_s;  // of the front axle, already measured
  if (v <= 0.0) {
    reach_ = periods_;
  } else {
    reach_ = ahead < 0.0
                 ? 0
                 : static_cast<int>(std::min<double>(std::floor(ahead / (v * ts) + 1e-9) + 1, periods_));
  }
}

double RoadPreviewSensor::profile_noise(int corner, double x) const noexcept {
  if (s_.noise_m == 0.0) return 0.0;
  const double p = x / s_.spacing_m;
  const auto i = static_cast<std::int64_t>(std::floor(p));
  const double f = p - static_cast<double>(i);
  const int t = corner % 2;  // the noise of a track: left (fl, rl) 0, right (fr, rr) 1
  return s_.noise_m * ((1.0 - f) * point_noise(s_.seed, t, i) + f * point_noise(s_.seed, t, i + 1));
}

double RoadPreviewSensor::column_height(int corner, double x) const noexcept {
  if (!(half_travel_m_ > 0.0) || !std::isfinite(x))
    return road_->corner_height(corner, x) + profile_noise(corner, x);
  // Piece by piece between the window's ends and the profile points inside it: the trapezoid rule for
  // the noise (linear between points: exact) and Simpson's for the road.
  const double a = x - half_travel_m_, b = x + half_travel_m_;
  double left = a, left_noise = profile_noise(corner, a), left_road = road_->corner_height(corner, a);
  double area = 0.0;
  for (auto i = static_cast<std::int64_t>(std::floor(a / s_.spacing_m)) + 1;; ++i) {
    const double node = std::min(static_cast<double>(i) * s_.spacing_m, b), width = node - left;
    const double noise = profile_noise(corner, node), road = road_->corner_height(corner, node);
    area += 0.5 * (left_noise + noise) * width +
            (left_road + 4.0 * road_->corner_height(corner, 0.5 * (left + node)) + road) * width / 6.0;
    if (node >= b) break;
    left = node;
    left_noise = noise;
    left_road = road;
  }
  return area / (b - a);
}

void RoadPreviewSensor::measure(double time_s, control::RoadPreview& out) const {
  if (out.heights.cols() != periods_) out.heights.setZero(4, periods_);
  const double v = road_->speed_mps(), front = road_->front_axle_distance(time_s),
               rear = front - road_->wheelbase_m();
  for (int j = 0; j < reach_; ++j) {
    const double travel = v * ts_ * j;
    for (int c = 0; c < 2; ++c) out.heights(c, j) = column_height(c, front + travel);
    for (int c = 2; c < 4; ++c) out.heights(c, j) = column_height(c, rear + travel);
  }
  for (int j = reach_; j < periods_; ++j)
    out.heights.col(j).setConstant(std::numeric_limits<double>::quiet_NaN());
  out.periods = reach_;
}

}  // namespace semiactive::sim
