#include "semiactive/road/iso8608_road.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <complex>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unsupported/Eigen/FFT>

namespace semiactive::road {
namespace {

constexpr std::string_view kClassNames = "ABCDEFGH";

void require(bool ok, const char* field, const std::string& condition, double value) {
  if (ok) return;
  std::ostringstream message;
  message << "ISO 8608 road: " << field << " must be " << condition << " (got " << value << ")";
  throw std::invalid_argument(message.str());
}

double fade(double s, double fade_length) {
  if (fade_length <= 0.0 || s >= fade_length) return 1.0;
  if (s <= 0.0) return 0.0;
  return 0.5 * (1.0 - std::cos(std::numbers::pi * s / fade_length));
}

}  // namespace

std::string_view to_string(RoadClass road_class) {
  return kClassNames.substr(static_cast<std::size_t>(road_class), 1);
}

RoadClass road_class_from_string(std::string_view text) {
  if (text.size() == 1) {
    const char c = static_cast<char>(std::toupper(static_cast<unsigned char>(text[0])));
    const auto index = kClassNames.find(c);
    if (index != std::string_view::npos) return static_cast<RoadClass>(index);
  }
  throw std::invalid_argument("ISO 8608 road class must be one of A..H (got '" + std::string(text) + "')");
}

double iso8608_reference_psd(RoadClass road_class) {
  return 16e-6 * std::pow(4.0, static_cast<int>(road_class));
}

double iso8608_psd(RoadClass road_class, double n_cycles_per_m) {
  const double ratio = n_cycles_per_m / kIsoReferenceFrequency;
  return iso8608_reference_psd(road_class) / (ratio * ratio);
}

Iso8608Road::Iso8608Road(const Iso8608Settings& settings) : settings_(settings) {
  const auto& s = settings;
  const int class_index = static_cast<int>(s.road_class);
  require(class_index >= 0 && class_index <= 7, "road_class", "A..H", class_index);
  require(std::isfinite(s.start_m), "start_m", "finite", s.start_m);
  require(std::isfinite(s.length_m) && s.length_m > 0.0, "length_m", "finite and > 0", s.length_m);
  require(std::isfinite(s.spacing_m) && s.spacing_m > 0.0, "spacing_m", "finite and > 0", s.spacing_m);
  require(s.length_m / s.spacing_m <= 1e8, "length_m / spacing_m", "<= 1e8 grid points",
          s.length_m / s.spacing_m);
  require(std::isfinite(s.min_frequency) && s.min_frequency > 0.0, "min_frequency", "finite and > 0 cycles/m",
          s.min_frequency);
  const double nyquist = 0.5 / s.spacing_m;
  require(std::isfinite(s.max_frequency) && s.max_frequency > s.min_frequency && s.max_frequency <= nyquist,
          "max_frequency",
          "> min_frequency and <= 1/(2 spacing_m) = " + std::to_string(nyquist) + " cycles/m",
          s.max_frequency);
  require(std::isfinite(s.fade_in_m) && s.fade_in_m >= 0.0, "fade_in_m", "finite and >= 0", s.fade_in_m);
  require(std::isfinite(s.fade_out_m) && s.fade_out_m >= 0.0, "fade_out_m", "finite and >= 0", s.fade_out_m);
  require(s.fade_in_m + s.fade_out_m <= s.length_m, "fade_in_m + fade_out_m", "<= length_m",
          s.fade_in_m + s.fade_out_m);

  const auto points = static_cast<std::size_t>(std::ceil(s.length_m / s.spacing_m)) + 1;
  std::size_t n_fft = 2;
  while (n_fft < points) n_fft *= 2;
  frequency_step_ = 1.0 / (static_cast<double>(n_fft) * s.spacing_m);
  const auto k_min = static_cast<std::size_t>(std::ceil(s.min_frequency / frequency_step_ - 1e-9));
  const auto k_max =
      std::min(static_cast<std::size_t>(std::floor(s.max_frequency / frequency_step_ + 1e-9)), n_fft / 2 - 1);
  require(k_min >= 1 && k_min <= k_max, "min_frequency",
          "resolvable by the road length (dn = " + std::to_string(frequency_step_) + " cycles/m)",
          s.min_frequency);

  std::mt19937_64 generator(s.seed);
  std::uniform_real_distribution<double> phase(0.0, 2.0 * std::numbers::pi);
  Eigen::FFT<double> fft;
  fft.SetFlag(Eigen::FFT<double>::Unscaled);  // inverse computes sum_k X_k exp(+2 pi i k m / N)
  std::vector<std::complex<double>> spectrum(n_fft);
  std::vector<std::complex<double>> signal(n_fft);

  for (auto* track : {&left_, &right_}) {
    std::fill(spectrum.begin(), spectrum.end(), std::complex<double>(0.0, 0.0));
    for (std::size_t k = k_min; k <= k_max; ++k) {
      const double n = static_cast<double>(k) * frequency_step_;
      const double amplitude = std::sqrt(2.0 * iso8608_psd(s.road_class, n) * frequency_step_);
      spectrum[k] = std::polar(amplitude, phase(generator));
    }
    fft.inv(signal, spectrum);
    track->resize(points);
    for (std::size_t i = 0; i < points; ++i) {
      const double x = static_cast<double>(i) * s.spacing_m;
      (*track)[i] = signal[i].real() * fade(x, s.fade_in_m) * fade(s.length_m - x, s.fade_out_m);
    }
  }
}

const std::vector<double>& Iso8608Road::samples(Track track) const {
  return track == Track::left ? left_ : right_;
}

double Iso8608Road::height(Track track, double distance_m) const {
  const double s = distance_m - settings_.start_m;
  if (!(s >= 0.0 && s <= settings_.length_m)) return 0.0;
  const auto& z = samples(track);
  const double u = s / settings_.spacing_m;
  auto i = static_cast<std::size_t>(u);
  if (i >= z.size() - 1) i = z.size() - 2;
  const double w = u - static_cast<double>(i);
  return z[i] + w * (z[i + 1] - z[i]);
}

}  // namespace semiactive::road
