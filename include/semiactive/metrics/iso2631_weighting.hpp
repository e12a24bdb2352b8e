#pragma once
/// ISO 2631-1 frequency weighting W_k (vertical acceleration, seated/standing/recumbent, z axis).
#include <array>
#include <complex>
#include <span>
#include <vector>

#include "semiactive/model/wk_weighting.hpp"

namespace semiactive::metrics {

/// The parameters of W_k (model/wk_weighting.hpp, which the MPC's W_k-weighted cost shares).
using WkParameters = model::WkParameters;

/// Analog W_k(s) = H_h(s) H_l(s) H_t(s) H_s(s) at s = 2 pi i f:
///   H_h = s^2 / (s^2 + w1 s / Q1 + w1^2)                 high-pass band limiting
///   H_l = w2^2 / (s^2 + w2 s / Q2 + w2^2)                low-pass band limiting
///   H_t = (1 + s / w3) / (1 + s / (Q4 w4) + s^2 / w4^2)  acceleration-velocity transition
///   H_s = (s^2 + w5 s / Q5 + w5^2) / (s^2 + w6 s / Q6 + w6^2)   upward step (gain (f5/f6)^2 ~ 0.5 below
///                                                               f5, 1 above f6)
/// @param f_hz frequency [Hz], >= 0.
std::complex<double> wk_response(double f_hz, const WkParameters& p = {});
/// |W_k(2 pi i f)| [-] (ISO 2631-1 Table 3 lists it x1000 at the one-third-octave frequencies).
double wk_magnitude(double f_hz, const WkParameters& p = {});

/// The digital W_k filter as one linear system over the states of its sections (s1, s2 of each biquad, in
/// cascade order): xf <- A xf + b x, y = c xf + d x, the same numbers WkFilter::step computes.
struct WkFilterStateSpace {
  Eigen::MatrixXd A;     ///< 2 sections x 2 sections
  Eigen::VectorXd b;     ///< 2 sections
  Eigen::RowVectorXd c;  ///< 2 sections
  double d = 0.0;
};

/// Digital W_k filter: the four analog sections, each discretised by the bilinear transform with
/// every corner frequency pre-warped (w -> 2 fs tan(w / (2 fs))), as a cascade of 4 biquads in
/// transposed direct form II. If f2 >= 0.45 fs the low-pass band-limiting section is left out (the
/// sampling band-limits the signal; a pre-warped 100 Hz pole cannot exist at or beyond Nyquist), so
/// for fs = 200 Hz the response deviates from the analog W_k near Nyquist only.
/// Streaming use (`step`) allocates nothing and never throws.
class WkFilter {
 public:
  /// @param fs_hz sampling frequency [Hz], > 4 f4 = 50 Hz (use >= 200 Hz for a faithful W_k up to 80 Hz).
  /// @throws std::invalid_argument if fs_hz is not finite or <= 4 f4 (= 50 Hz).
  explicit WkFilter(double fs_hz, const WkParameters& p = {});

  /// Filters one sample [m/s^2] -> weighted sample [m/s^2].
  double step(double x);
  /// Zeroes the filter state.
  void reset();
  /// Filters a whole signal from a zero state (does not change this filter's state).
  std::vector<double> apply(std::span<const double> x) const;
  /// Magnitude of the digital response at f [Hz] (for checks against wk_magnitude).
  double magnitude(double f_hz) const;

  double sampling_frequency() const { return fs_hz_; }
  /// The cascade as one state-space system (for an optimisation that weights what the metrics weight).
  WkFilterStateSpace state_space() const;

 private:
  struct Biquad {
    double b0 = 1, b1 = 0, b2 = 0, a1 = 0, a2 = 0;  // normalised, a0 = 1
    double s1 = 0, s2 = 0;                          // TDF-II state
  };
  double fs_hz_;
  std::array<Biquad, 4> sections_{};
  int section_count_ = 0;
};

/// Weighted RMS a_w = rms(W_k a) of an acceleration signal a [m/s^2] sampled at fs [Hz].
/// The first `settle_s` seconds of the filtered signal are left out of the RMS (filter transient;
/// the 0.4 Hz high-pass takes ~2-3 s to settle); 0 keeps every sample.
/// @throws std::invalid_argument if nothing remains after settle_s, or as WkFilter.
double weighted_rms(std::span<const double> acceleration, double fs_hz, double settle_s = 0.0);

}  // namespace semiactive::metrics
