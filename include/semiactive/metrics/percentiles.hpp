#pragma once
/// Percentiles of a sample (e.g. per-step controller computation times).
#include <span>

namespace semiactive::metrics {

/// p-th percentile, p in [0, 100], by linear interpolation between order statistics
/// (Hyndman-Fan type 7, the default of NumPy and R): rank r = p/100 (N - 1) on the sorted sample.
/// @throws std::invalid_argument if x is empty, p outside [0, 100], or x holds a NaN.
double percentile(std::span<const double> x, double p);

/// The summary used against the real-time budget.
struct Percentiles {
  double p50 = 0.0;  ///< median
  double p99 = 0.0;  ///< 99th percentile
  double max = 0.0;  ///< largest value
};

/// p50, p99 and max in one sort. @throws std::invalid_argument as percentile().
Percentiles percentiles(std::span<const double> x);

}  // namespace semiactive::metrics
