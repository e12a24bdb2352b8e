#pragma once
/// Basic statistics of a sampled signal.
#include <span>

namespace semiactive::metrics {

/// Root mean square sqrt(mean(x^2)) [unit of x]. @throws std::invalid_argument if x is empty.
double rms(std::span<const double> x);
/// Peak value max |x_i| [unit of x]. @throws std::invalid_argument if x is empty.
double peak(std::span<const double> x);
/// Arithmetic mean [unit of x]. @throws std::invalid_argument if x is empty.
double mean(std::span<const double> x);

}  // namespace semiactive::metrics
