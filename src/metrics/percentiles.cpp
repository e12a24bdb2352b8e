#include "semiactive/metrics/percentiles.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace semiactive::metrics {
namespace {

std::vector<double> sorted_copy(std::span<const double> x) {
  if (x.empty()) throw std::invalid_argument("percentile: the sample is empty");
  std::vector<double> sorted(x.begin(), x.end());
  for (double v : sorted)
    if (std::isnan(v)) throw std::invalid_argument("percentile: the sample holds a NaN");
  std::sort(sorted.begin(), sorted.end());
  return sorted;
}

double sorted_percentile(const std::vector<double>& sorted, double p) {
  if (!(p >= 0.0 && p <= 100.0))
    throw std::invalid_argument("percentile: p must lie in [0, 100] (got " + std::to_string(p) + ")");
  const double rank = p / 100.0 * static_cast<double>(sorted.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(rank));
  const auto above = std::min(below + 1, sorted.size() - 1);
  const double w = rank - static_cast<double>(below);
  return sorted[below] + w * (sorted[above] - sorted[below]);
}

}  // namespace

double percentile(std::span<const double> x, double p) {
  return sorted_percentile(sorted_copy(x), p);
}

Percentiles percentiles(std::span<const double> x) {
  const auto sorted = sorted_copy(x);
  return {sorted_percentile(sorted, 50.0), sorted_percentile(sorted, 99.0), sorted.back()};
}

}  // namespace semiactive::metrics
