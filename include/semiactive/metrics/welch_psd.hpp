#pragma once
/// Welch power spectral density estimate.
#include <cstddef>
#include <span>
#include <vector>

namespace semiactive::metrics {

/// One-sided PSD: density[i] at frequency[i] = i fs / segment_length, i = 0 .. segment_length/2.
struct Psd {
  std::vector<double> frequency;  ///< [Hz] (or cycles/m when fs is in samples/m)
  std::vector<double> density;    ///< [unit^2 / Hz] (or unit^2 / (cycles/m)); integrates to the variance
};

/// Welch's method: Hann-windowed segments of `segment_length` samples (a power of two is fastest),
/// 50 % overlap, each segment's mean removed, periodograms averaged; one-sided density scaling
/// 2 |X_k|^2 / (fs sum w^2) (DC and Nyquist bins not doubled), so sum(density) * fs/segment_length
/// approximates the variance. FFT: Eigen's unsupported FFT module (kissfft).
/// @throws std::invalid_argument if segment_length < 8, x shorter than one segment, or fs <= 0.
Psd welch_psd(std::span<const double> x, double fs, std::size_t segment_length);

/// Mean of `psd.density` over the bins with lo <= frequency < hi; NaN if no bin lies there.
double band_average(const Psd& psd, double lo, double hi);

}  // namespace semiactive::metrics
