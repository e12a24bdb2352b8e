#pragma once
/// A road sensor ahead of the front axle (a camera or lidar height profile), for the look-ahead
/// preview of the MPC. Scenario table:
///
///   [preview]  distance (m ahead of the front axle it measures, > 0), noise (m, standard deviation of a
///              profile point, default 0), delay (s, from measurement to use, default 0), seed (default:
///              the sensors' seed), spacing (m between profile points, default 0.05), resampling ("mean",
///              default, or "point": how a column is made from the profile)
///
/// At time t the sensor has measured the road up to x_f(t - delay) + distance along each track; a point
/// is measured once (its noise is fixed: noise of profile point i is a function of (seed, track, i)), and
/// the profile is linearly interpolated between points. measure() gives the height under every wheel
/// at t + j Ts for the periods the sensor has reached; beyond its reach nothing is made up. A column is
/// the profile's mean over the period's travel centred on the wheel's point ("mean": the points between
/// two columns are measured too, and a column of 2.8 points at 100 km/h carries about 0.55 of a point's
/// noise), or the profile at that point ("point"); at standstill both are the point's height.
#include <cstdint>

#include "semiactive/control/controller.hpp"
#include "semiactive/road/wheel_road.hpp"

namespace semiactive::sim {

/// The finest profile a sensor gives [m] (a column averages at most a few hundred points).
inline constexpr double kMinPreviewSpacing = 0.001;

/// How a column of the preview is made from the sensor's profile.
enum class PreviewResampling { mean, point };

struct RoadPreviewSettings {
  double distance_m = 0.0;  ///< 0: no sensor
  double noise_m = 0.0;
  double delay_s = 0.0;
  double spacing_m = 0.05;  ///< in [kMinPreviewSpacing, 1] m
  PreviewResampling resampling = PreviewResampling::mean;
  std::uint64_t seed = 1;
};

/// How far ahead of the front axle the sensor's columns reach [m] at the speed: its distance, less half a
/// period's travel with the mean resampling (a column's window ends half a period's travel past its point).
double column_reach_m(const RoadPreviewSettings& settings, double speed_mps, double ts) noexcept;

class RoadPreviewSensor {
 public:
  /// @param periods  columns of the previews to fill (the longest horizon a law may use)
  /// @throws std::invalid_argument on settings out of range (naming the key).
  RoadPreviewSensor(const road::WheelRoad& road, const RoadPreviewSettings& settings, double ts, int periods);

  /// Fills `out` (resized here once, then no allocation) for time t [s].
  void measure(double time_s, control::RoadPreview& out) const;
  /// Periods ahead of the front axle the sensor reaches at the road's speed.
  int reach_periods() const noexcept { return reach_; }

 private:
  /// The sensor's error at `distance_m` of corner c's axle (0 fl .. 3 rr): the noise of its track's profile.
  double profile_noise(int corner, double distance_m) const noexcept;
  /// The column at `distance_m`: the profile's mean over [d - travel / 2, d + travel / 2], or its point.
  double column_height(int corner, double distance_m) const noexcept;
  const road::WheelRoad* road_;
  RoadPreviewSettings s_;
  double ts_;
  int periods_;
  int reach_;
  double half_travel_m_;  ///< half a period's travel: 0 with the point resampling
};

}  // namespace semiactive::sim
