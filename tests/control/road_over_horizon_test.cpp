// The look-ahead road over the horizon at the estimator's level: the offset of the estimator's road from
// the sensor's profile under the wheels through a first-order low-pass, checked against the discrete
// transfer function worked out by hand (the DC gain 1, the gain at the wheel hop), the former form (the
// profile's changes on the estimate now) at offset time 0, no allocation, and the set-up errors.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>
#include <string>

#include "../support/allocation_counter.hpp"
#include "mpc_test_support.hpp"
#include "semiactive/control/road_over_horizon.hpp"

namespace semiactive::control {
namespace {

using testing::SedanFixture;
using RoadColumns = Eigen::Matrix<double, 4, Eigen::Dynamic>;

constexpr double kTs = 0.005;
constexpr double kSpeed = 27.8;  // m/s
constexpr int kColumns = 30;
constexpr double kWheelbase = 2.7;  // m

/// A road under each wheel that the test knows at every period j from now, period k [m]: a sum of
/// sinusoids in the distance travelled, the right track shifted, the rear the front 2.7 m behind.
double road_height(int corner, int k) {
  const double x = kSpeed * kTs * k - (corner >= 2 ? kWheelbase : 0.0) + (corner % 2 == 1 ? 0.37 : 0.0);
  return 0.004 * std::sin(0.9 * x) + 0.0015 * std::sin(5.3 * x + 0.4) + 0.0006 * std::sin(17.0 * x + 1.1);
}

/// The sensor's profile at period k: the road at the periods ahead, in the sensor's frame (5 mm above).
void measure(int k, RoadPreview& p) {
  for (int j = 0; j < kColumns; ++j)
    for (int c = 0; c < 4; ++c) p.heights(c, j) = road_height(c, k + j) + 0.005;
  p.periods = kColumns;
}

TEST(RoadOverHorizon, TheEstimatorSetsTheLevelAndTheSensorTheFastRoad) {
  // The estimator's road: the true one with a bias of 2 mm and an error at 15 Hz (the wheel hop) of 1 mm.
  constexpr double kTau = 0.1, kHop = 15.0, kBias = 0.002, kError = 0.001;
  RoadOverHorizon r(RoadPreviewKind::look_ahead, 0.0, kColumns, kWheelbase, kTs, kTau);
  RoadPreview p;
  p.heights.setZero(4, kColumns + 5);
  RoadColumns road(4, kColumns);
  const double omega = 2.0 * M_PI * kHop * kTs;  // rad a period
  // The low-pass y_k = y_k-1 + g (u_k - y_k-1), g = 1 - exp(-Ts / tau): H(z) = g z / (z - (1 - g)). The road
  // under the wheels is the sensor's less its frame plus H applied to the estimator's error.
  const double g = 1.0 - std::exp(-kTs / kTau);
  const std::complex<double> z = std::polar(1.0, omega);
  const std::complex<double> h = g * z / (z - (1.0 - g));
  double worst = 0.0;
  for (int k = 0; k < 600; ++k) {
    measure(k, p);
    model::CornerVector w;
    for (int c = 0; c < 4; ++c) w(c) = road_height(c, k) + kBias + kError * std::sin(omega * k);
    const ControllerInput in{k * kTs, nullptr, nullptr, &w, kSpeed, &p};
    const ::semiactive::testing::AllocationCounter counter;
    r.predict(in, w, road);
    ASSERT_EQ(counter.allocations(), 0u) << k;
    if (k < 300) continue;  // the start (the first reading's offset) decays as exp(-t / tau): 1.5 s
    // The offset's input is u = bias + error - 5 mm; its steady state: the DC gain 1 and the sinusoid
    // through H (the first reading's transient is exp(-1.5 / 0.1) of it, rounding level).
    const double expected_offset = kBias - 0.005 + kError * (std::abs(h) * std::sin(omega * k + std::arg(h)));
    for (int j = 0; j < kColumns; ++j)
      for (int c = 0; c < 4; ++c)
        worst = std::max(worst, std::abs(road(c, j) - (road_height(c, k + j) + 0.005 + expected_offset)));
  }
  EXPECT_LT(worst, 1e-9);
  // At the wheel hop the estimator's error is cut to a tenth (1 / (omega tau) for omega tau >> 1).
  EXPECT_NEAR(std::abs(h), 1.0 / (2.0 * M_PI * kHop * kTau), 0.01);
}

TEST(RoadOverHorizon, OffsetTimeZeroAddsTheProfilesChangesToTheEstimateNow) {
  RoadOverHorizon r(RoadPreviewKind::look_ahead, 0.0, kColumns, kWheelbase, kTs, 0.0);
  RoadPreview p;
  p.heights.setZero(4, kColumns);
  RoadColumns road(4, kColumns);
  for (int k = 0; k < 40; ++k) {
    measure(k, p);
    model::CornerVector w;
    for (int c = 0; c < 4; ++c) w(c) = road_height(c, k) + 0.003 * std::cos(0.7 * k);
    const ControllerInput in{k * kTs, nullptr, nullptr, &w, kSpeed, &p};
    r.predict(in, w, road);
    for (int j = 0; j < kColumns; ++j)
      ASSERT_LT((road.col(j) - (w + p.heights.col(j) - p.heights.col(0))).cwiseAbs().maxCoeff(), 1e-15);
  }
}

TEST(RoadOverHorizon, WithoutAReadingTheRoadIsHeldAndTheLevelKept) {
  RoadOverHorizon r(RoadPreviewKind::look_ahead, 0.0, kColumns, kWheelbase, kTs, 0.1);
  RoadPreview p;
  p.heights.setZero(4, kColumns);
  RoadColumns road(4, kColumns);
  measure(0, p);
  const model::CornerVector w = model::CornerVector::Constant(0.01);
  r.predict({0.0, nullptr, nullptr, &w, kSpeed, &p}, w, road);
  const model::CornerVector offset = r.profile_offset();
  p.periods = kColumns - 1;  // short of the horizon: not used
  r.predict({kTs, nullptr, nullptr, &w, kSpeed, &p}, w, road);
  EXPECT_TRUE(road.isApprox(w.replicate(1, kColumns)));
  EXPECT_TRUE(r.profile_offset().isApprox(offset));
  r.reset();
  EXPECT_TRUE(r.profile_offset().isZero());
}

TEST(RoadOverHorizon, RefusesAnOffsetTimeThatIsNotATime) {
  for (double bad : {-0.1, std::nan(""), std::numeric_limits<double>::infinity()}) {
    try {
      RoadOverHorizon r(RoadPreviewKind::look_ahead, 0.0, kColumns, kWheelbase, kTs, bad);
      ADD_FAILURE() << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("preview_offset_time"), std::string::npos) << e.what();
    }
  }
  // Through a law's table: the file and the key named.
  SedanFixture f;
  for (const char* law : {"lpv-mpc", "nmpc"}) {
    ::semiactive::testing::ParsedSettings t("preview_offset_time = -1.0\n");
    try {
      catalogue::make_controller(law, f.context, &t.table);
      ADD_FAILURE() << law;
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("settings.toml"), std::string::npos) << what;
      EXPECT_NE(what.find("preview_offset_time"), std::string::npos) << what;
    }
  }
}

}  // namespace
}  // namespace semiactive::control
