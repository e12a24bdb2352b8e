#include "semiactive/metrics/iso2631_weighting.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace semiactive::metrics {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

/// Analog biquad (B0 s^2 + B1 s + B2) / (A0 s^2 + A1 s + A2).
struct AnalogBiquad {
  double B0, B1, B2, A0, A1, A2;
};

std::complex<double> evaluate(const AnalogBiquad& h, std::complex<double> s) {
  return (h.B0 * s * s + h.B1 * s + h.B2) / (h.A0 * s * s + h.A1 * s + h.A2);
}

/// The four sections for angular corner frequencies w[1..6] (index 0 unused).
std::array<AnalogBiquad, 4> sections(const std::array<double, 7>& w, const WkParameters& p) {
  return {{
      {1.0, 0.0, 0.0, 1.0, w[1] / p.q1, w[1] * w[1]},                         // high-pass
      {0.0, 0.0, w[2] * w[2], 1.0, w[2] / p.q2, w[2] * w[2]},                 // low-pass
      {0.0, w[4] * w[4] / w[3], w[4] * w[4], 1.0, w[4] / p.q4, w[4] * w[4]},  // a-v transition
      {1.0, w[5] / p.q5, w[5] * w[5], 1.0, w[6] / p.q6, w[6] * w[6]},         // upward step
  }};
}

std::array<double, 7> corner_frequencies(const WkParameters& p) {
  return {0.0, kTwoPi * p.f1, kTwoPi * p.f2, kTwoPi * p.f3, kTwoPi * p.f4, kTwoPi * p.f5, kTwoPi * p.f6};
}

}  // namespace

std::complex<double> wk_response(double f_hz, const WkParameters& p) {
  const std::complex<double> s(0.0, kTwoPi * f_hz);
  std::complex<double> h(1.0, 0.0);
  for (const auto& section : sections(corner_frequencies(p), p)) h *= evaluate(section, s);
  return h;
}

double wk_magnitude(double f_hz, const WkParameters& p) {
  return std::abs(wk_response(f_hz, p));
}

WkFilter::WkFilter(double fs_hz, const WkParameters& p) : fs_hz_(fs_hz) {
  if (!std::isfinite(fs_hz) || !(fs_hz > 4.0 * p.f4))
    throw std::invalid_argument("W_k filter: sampling frequency must be finite and > " +
                                std::to_string(4.0 * p.f4) + " Hz (got " + std::to_string(fs_hz) + ")");
  const double k = 2.0 * fs_hz;
  auto w = corner_frequencies(p);
  const bool with_low_pass = p.f2 < 0.45 * fs_hz;
  for (std::size_t i = 1; i < w.size(); ++i)
    if (i != 2 || with_low_pass) w[i] = k * std::tan(w[i] / k);  // pre-warping
  const auto analog = sections(w, p);
  section_count_ = 0;
  for (std::size_t i = 0; i < analog.size(); ++i) {
    if (i == 1 && !with_low_pass) continue;
    const auto& h = analog[i];
    const double k2 = k * k;
    const double a0 = h.A0 * k2 + h.A1 * k + h.A2;
    Biquad& q = sections_[static_cast<std::size_t>(section_count_++)];
    q.b0 = (h.B0 * k2 + h.B1 * k + h.B2) / a0;
    q.b1 = (-2.0 * h.B0 * k2 + 2.0 * h.B2) / a0;
    q.b2 = (h.B0 * k2 - h.B1 * k + h.B2) / a0;
    q.a1 = (-2.0 * h.A0 * k2 + 2.0 * h.A2) / a0;
    q.a2 = (h.A0 * k2 - h.A1 * k + h.A2) / a0;
  }
}

double WkFilter::step(double x) {
  for (int i = 0; i < section_count_; ++i) {
    Biquad& q = sections_[static_cast<std::size_t>(i)];
    const double y = q.b0 * x + q.s1;
    q.s1 = q.b1 * x - q.a1 * y + q.s2;
    q.s2 = q.b2 * x - q.a2 * y;
    x = y;
  }
  return x;
}

void WkFilter::reset() {
  for (auto& q : sections_) q.s1 = q.s2 = 0.0;
}

std::vector<double> WkFilter::apply(std::span<const double> x) const {
  WkFilter filter = *this;
  filter.reset();
  std::vector<double> y;
  y.reserve(x.size());
  for (double v : x) y.push_back(filter.step(v));
  return y;
}

WkFilterStateSpace WkFilter::state_space() const {
  // Each quantity as a row of coefficients over [section states; x], the sections applied in turn.
  const Eigen::Index n = 2 * section_count_;
  Eigen::MatrixXd next = Eigen::MatrixXd::Zero(n, n + 1);
  Eigen::RowVectorXd u = Eigen::RowVectorXd::Unit(n + 1, n);
  for (int i = 0; i < section_count_; ++i) {
    const Biquad& q = sections_[static_cast<std::size_t>(i)];
    const Eigen::RowVectorXd y = q.b0 * u + Eigen::RowVectorXd::Unit(n + 1, 2 * i);
    next.row(2 * i) = q.b1 * u - q.a1 * y + Eigen::RowVectorXd::Unit(n + 1, 2 * i + 1);
    next.row(2 * i + 1) = q.b2 * u - q.a2 * y;
    u = y;
  }
  return {next.leftCols(n), next.col(n), u.head(n), u(n)};
}

double WkFilter::magnitude(double f_hz) const {
  const std::complex<double> z_inv = std::polar(1.0, -kTwoPi * f_hz / fs_hz_);
  std::complex<double> h(1.0, 0.0);
  for (int i = 0; i < section_count_; ++i) {
    const Biquad& q = sections_[static_cast<std::size_t>(i)];
    h *= (q.b0 + q.b1 * z_inv + q.b2 * z_inv * z_inv) / (1.0 + q.a1 * z_inv + q.a2 * z_inv * z_inv);
  }
  return std::abs(h);
}

double weighted_rms(std::span<const double> acceleration, double fs_hz, double settle_s) {
  const WkFilter filter(fs_hz);
  if (!std::isfinite(settle_s) || settle_s < 0.0)
    throw std::invalid_argument("weighted_rms: settle_s must be finite and >= 0");
  const auto skip = static_cast<std::size_t>(std::floor(settle_s * fs_hz));
  if (skip >= acceleration.size())
    throw std::invalid_argument("weighted_rms: no samples left after the settling time");
  const auto weighted = filter.apply(acceleration);
  double sum = 0.0;
  for (std::size_t i = skip; i < weighted.size(); ++i) sum += weighted[i] * weighted[i];
  return std::sqrt(sum / static_cast<double>(weighted.size() - skip));
}

}  // namespace semiactive::metrics
