#include "semiactive/road/cosine_bump.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace semiactive::road {

CosineBump::CosineBump(double start_m, double length_m, double height_m, TrackSelection tracks)
    : start_m_(start_m), length_m_(length_m), height_m_(height_m), tracks_(tracks) {
  if (!std::isfinite(start_m)) throw std::invalid_argument("cosine bump: start_m must be finite");
  if (!(length_m > 0.0) || !std::isfinite(length_m))
    throw std::invalid_argument("cosine bump: length_m must be finite and > 0 (got " +
                                std::to_string(length_m) + ")");
  if (!std::isfinite(height_m)) throw std::invalid_argument("cosine bump: height_m must be finite");
}

double CosineBump::height(Track track, double distance_m) const {
  if (!covers(tracks_, track)) return 0.0;
  const double s = distance_m - start_m_;
  if (!(s >= 0.0 && s <= length_m_)) return 0.0;
  return 0.5 * height_m_ * (1.0 - std::cos(2.0 * std::numbers::pi * s / length_m_));
}

}  // namespace semiactive::road
