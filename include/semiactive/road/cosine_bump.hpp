#pragma once
/// A single cosine ("1 - cos") bump.
#include "semiactive/road/road_profile.hpp"

namespace semiactive::road {

/// Which tracks a bump (or another segment) lies on.
/// `both` = frontal bump (all four wheels), `left` = lateral bump under the left wheels only.
enum class TrackSelection { both, left, right };

/// Returns true when `selection` covers `track`.
constexpr bool covers(TrackSelection selection, Track track) {
  return selection == TrackSelection::both || (selection == TrackSelection::left && track == Track::left) ||
         (selection == TrackSelection::right && track == Track::right);
}

/// Cosine bump z(x) = h/2 (1 - cos(2 pi (x - x_s) / l)) for x_s <= x <= x_s + l, 0 elsewhere.
/// The peak h is reached at the middle x_s + l/2; height and slope are continuous at both ends.
/// A negative height gives a pothole of the same shape.
class CosineBump final : public RoadProfile {
 public:
  /// @param start_m   x_s, distance where the bump begins [m]
  /// @param length_m  l, bump length along the path [m], > 0
  /// @param height_m  h, peak height [m], finite (may be negative)
  /// @param tracks    tracks under the bump
  /// @throws std::invalid_argument naming the offending field.
  CosineBump(double start_m, double length_m, double height_m, TrackSelection tracks);

  double height(Track track, double distance_m) const override;
  double start_m() const override { return start_m_; }
  double end_m() const override { return start_m_ + length_m_; }

  double length_m() const { return length_m_; }
  double peak_height_m() const { return height_m_; }
  TrackSelection tracks() const { return tracks_; }

 private:
  double start_m_;
  double length_m_;
  double height_m_;
  TrackSelection tracks_;
};

}  // namespace semiactive::road
