#pragma once
/// ISO 8608 random road profile (classes A to H), tabulated at construction.
#include <cstdint>
#include <string_view>
#include <vector>

#include "semiactive/road/road_profile.hpp"

namespace semiactive::road {

/// ISO 8608 road roughness class; A is the smoothest.
enum class RoadClass { A = 0, B, C, D, E, F, G, H };

/// Class letter ("A".."H").
std::string_view to_string(RoadClass road_class);
/// Parses "A".."H" (also lower case). @throws std::invalid_argument on any other text.
RoadClass road_class_from_string(std::string_view text);

/// Reference spatial frequency of ISO 8608, n0 = 0.1 cycles/m.
inline constexpr double kIsoReferenceFrequency = 0.1;

/// Displacement PSD at n0 of a class, at the geometric mean of its band [m^3]:
/// A 16e-6, B 64e-6, C 256e-6, D 1024e-6, ... (x4 per class, ISO 8608 Table 1).
double iso8608_reference_psd(RoadClass road_class);

/// One-sided displacement PSD G_d(n) = G_d(n0) (n / n0)^-2 [m^3] at spatial frequency n [cycles/m] > 0.
double iso8608_psd(RoadClass road_class, double n_cycles_per_m);

/// Settings of an ISO 8608 random road. Aggregate with in-class defaults.
struct Iso8608Settings {
  RoadClass road_class = RoadClass::C;
  std::uint64_t seed = 1;       ///< seed of std::mt19937_64; same seed -> same road, bit for bit
  double start_m = 0.0;         ///< distance where the road begins [m]
  double length_m = 1000.0;     ///< length of the road [m], > 0
  double spacing_m = 0.01;      ///< tabulation grid step dx [m], > 0 (Nyquist 1/(2 dx) cycles/m)
  double min_frequency = 0.01;  ///< lowest spatial frequency of the sum [cycles/m], > 0
  double max_frequency = 10.0;  ///< highest spatial frequency [cycles/m], <= 1/(2 dx)
  double fade_in_m = 0.0;       ///< length of the smooth (raised-cosine) fade-in [m], >= 0
  double fade_out_m = 0.0;      ///< length of the smooth fade-out at the end [m], >= 0
};

/// ISO 8608 random road, independent left and right tracks.
///
/// Method: sum of harmonics with random phases (ISO 8608:2016 Annex; D. Cebon, "Handbook of Vehicle-Road
/// Interaction", 1999; Agostinacchio, Ciampa, Olita, "The vibrations induced by surface irregularities in
/// road pavements - a Matlab approach", Eur. Transp. Res. Rev. 6, 2014):
///
///     z(x) = sum_k sqrt(2 G_d(n_k) dn) cos(2 pi n_k (x - x_s) + phi_k),   phi_k ~ U[0, 2 pi)
///
/// with n_k = k dn, dn = 1 / (N dx), over min_frequency <= n_k <= max_frequency, N the FFT size
/// (the smallest power of two covering the length). Each harmonic carries the power G_d(n_k) dn, so
/// the one-sided PSD of z is G_d(n) in the band and zero outside it. The sum is evaluated on the grid
/// x_s + i dx at once by one inverse FFT (same numbers as the explicit sum), then `height` interpolates
/// linearly: O(1) per call. Left phases are drawn first, then right phases, from one std::mt19937_64(seed).
/// The optional fade-in/out multiplies by 0.5 (1 - cos(pi s / L_fade)) so the car does not meet a step.
class Iso8608Road final : public RoadProfile {
 public:
  /// @throws std::invalid_argument naming the offending field.
  explicit Iso8608Road(const Iso8608Settings& settings);

  double height(Track track, double distance_m) const override;
  double start_m() const override { return settings_.start_m; }
  double end_m() const override { return settings_.start_m + settings_.length_m; }

  const Iso8608Settings& settings() const { return settings_; }
  /// Tabulated heights of a track on the grid start_m + i * spacing_m [m], size samples().
  const std::vector<double>& samples(Track track) const;
  /// Frequency step of the harmonics dn [cycles/m].
  double frequency_step() const { return frequency_step_; }

 private:
  Iso8608Settings settings_;
  double frequency_step_ = 0.0;
  std::vector<double> left_;
  std::vector<double> right_;
};

}  // namespace semiactive::road
