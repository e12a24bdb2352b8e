#include "semiactive/metrics/welch_psd.hpp"

#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <unsupported/Eigen/FFT>

namespace semiactive::metrics {

Psd welch_psd(std::span<const double> x, double fs, std::size_t segment_length) {
  if (!std::isfinite(fs) || !(fs > 0.0)) throw std::invalid_argument("welch_psd: fs must be finite and > 0");
  if (segment_length < 8) throw std::invalid_argument("welch_psd: segment_length must be >= 8");
  if (x.size() < segment_length)
    throw std::invalid_argument("welch_psd: the signal (" + std::to_string(x.size()) +
                                " samples) is shorter than one segment (" + std::to_string(segment_length) +
                                ")");
  const std::size_t n = segment_length;
  const std::size_t hop = n / 2;
  // Periodic Hann window (the DFT-even form used for spectral analysis).
  std::vector<double> window(n);
  double window_power = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    window[i] =
        0.5 * (1.0 - std::cos(2.0 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n)));
    window_power += window[i] * window[i];
  }
  const std::size_t bins = n / 2 + 1;
  Psd psd;
  psd.frequency.resize(bins);
  psd.density.assign(bins, 0.0);
  for (std::size_t k = 0; k < bins; ++k)
    psd.frequency[k] = static_cast<double>(k) * fs / static_cast<double>(n);

  Eigen::FFT<double> fft;
  std::vector<double> segment(n);
  std::vector<std::complex<double>> spectrum;
  std::size_t count = 0;
  for (std::size_t begin = 0; begin + n <= x.size(); begin += hop, ++count) {
    double segment_mean = 0.0;
    for (std::size_t i = 0; i < n; ++i) segment_mean += x[begin + i];
    segment_mean /= static_cast<double>(n);
    for (std::size_t i = 0; i < n; ++i) segment[i] = (x[begin + i] - segment_mean) * window[i];
    fft.fwd(spectrum, segment);
    for (std::size_t k = 0; k < bins; ++k) psd.density[k] += std::norm(spectrum[k]);
  }
  const double scale = 1.0 / (fs * window_power * static_cast<double>(count));
  for (std::size_t k = 0; k < bins; ++k) {
    const bool edge = k == 0 || (n % 2 == 0 && k == bins - 1);
    psd.density[k] *= (edge ? 1.0 : 2.0) * scale;
  }
  return psd;
}

double band_average(const Psd& psd, double lo, double hi) {
  double sum = 0.0;
  std::size_t count = 0;
  for (std::size_t k = 0; k < psd.frequency.size(); ++k)
    if (psd.frequency[k] >= lo && psd.frequency[k] < hi) {
      sum += psd.density[k];
      ++count;
    }
  return count > 0 ? sum / static_cast<double>(count) : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace semiactive::metrics
