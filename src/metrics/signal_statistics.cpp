#include "semiactive/metrics/signal_statistics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace semiactive::metrics {
namespace {
void require_samples(std::span<const double> x, const char* what) {
  if (x.empty()) throw std::invalid_argument(std::string(what) + ": the signal is empty");
}
}  // namespace

double rms(std::span<const double> x) {
  require_samples(x, "rms");
  double sum = 0.0;
  for (double v : x) sum += v * v;
  return std::sqrt(sum / static_cast<double>(x.size()));
}

double peak(std::span<const double> x) {
  require_samples(x, "peak");
  double m = 0.0;
  for (double v : x) m = std::max(m, std::abs(v));
  return m;
}

double mean(std::span<const double> x) {
  require_samples(x, "mean");
  double sum = 0.0;
  for (double v : x) sum += v;
  return sum / static_cast<double>(x.size());
}

}  // namespace semiactive::metrics
