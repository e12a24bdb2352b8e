// The wheelbase preview: the rear wheels' road over the horizon from the front wheels' history, checked
// against the delayed front road interpolated independently, for the class and for the two laws that use
// it (lpv-mpc and nmpc), and its set-up errors.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>

#include "../support/allocation_counter.hpp"
#include "mpc_test_support.hpp"
#include "semiactive/control/lpv_mpc.hpp"
#include "semiactive/control/nonlinear_mpc.hpp"
#include "semiactive/control/wheelbase_preview.hpp"

namespace semiactive::control {
namespace {

using testing::SedanFixture;
using RoadColumns = Eigen::Matrix<double, 4, Eigen::Dynamic>;

constexpr double kSpeed = 20.0;  // m/s: the rear meets the front's road L / v = 27 periods later

model::CornerVector front_road(int k) {
  return testing::bump_front_road(k);
}

/// The front's road `periods_ago` before period k, interpolated linearly between periods.
Eigen::Vector2d front_at(int k, double periods_ago) {
  const double kk = k - periods_ago;
  const auto i = static_cast<int>(std::floor(kk));
  return (1.0 - (kk - i)) * front_road(i).head<2>() + (kk - i) * front_road(i + 1).head<2>();
}

/// Checks the road over the horizon of period k: now the estimate, the front held, the rear at j the front's
/// road of (delay - j) periods ago moved to the rear's estimated level (the front's now beyond the delay).
void expect_rear_follows_the_front(const RoadColumns& r, int k, double delay) {
  const model::CornerVector w = front_road(k);
  ASSERT_TRUE(r.col(0).isApprox(w)) << k;
  ASSERT_TRUE(r.topRows<2>().isApprox(w.head<2>().replicate(1, r.cols()))) << k;
  for (Eigen::Index j = 1; j < r.cols(); ++j) {
    const double jd = static_cast<double>(j);
    const Eigen::Vector2d expected = w.tail<2>() +
                                     (jd < delay ? front_at(k, delay - jd) : Eigen::Vector2d(w.head<2>())) -
                                     front_at(k, delay);
    ASSERT_LT((r.col(j).tail<2>() - expected).cwiseAbs().maxCoeff(), 1e-12) << k << " " << j;
  }
}

TEST(WheelbasePreview, TheRearWheelsGetTheFrontsHistory) {
  SedanFixture f;
  const double wheelbase = f.car.parameters().wheelbase();
  WheelbasePreview preview(wheelbase, f.discrete.ts);
  const double delay = wheelbase / (kSpeed * f.discrete.ts);
  RoadColumns road(4, 41);
  for (int k = 0; k < 90; ++k) {
    const model::CornerVector w = front_road(k);
    road.colwise() = w;
    preview.push(w);
    const bool wrote = preview.predict(kSpeed, w, road);
    // Until the car has driven a wheelbase the rear's road ahead is not known: the road is left held.
    ASSERT_EQ(wrote, k + 1 > delay) << k;
    if (!wrote) {
      ASSERT_TRUE(road.isApprox(w.replicate(1, road.cols())));
      continue;
    }
    expect_rear_follows_the_front(road, k, delay);
  }
  // No speed (0: unknown) or a car too slow for the history: the road is left alone.
  road.setConstant(7.0);
  EXPECT_FALSE(preview.predict(0.0, front_road(90), road));
  EXPECT_FALSE(preview.predict(std::nan(""), front_road(90), road));
  EXPECT_FALSE(preview.predict(0.1, front_road(90), road));
  EXPECT_TRUE((road.array() == 7.0).all());
  // A new run forgets the last one's road.
  preview.reset();
  preview.push(front_road(0));
  EXPECT_FALSE(preview.predict(kSpeed, front_road(0), road));
}

TEST(WheelbasePreview, AFaultyEstimateKeepsTheHistorysTimeBase) {
  // One column a period: a period whose estimate is not finite holds the last finite one, so the road of
  // L / v ago is still read at the right period (a skipped column would shift every later prediction).
  SedanFixture f;
  const double wheelbase = f.car.parameters().wheelbase();
  WheelbasePreview preview(wheelbase, f.discrete.ts);
  const double delay = wheelbase / (kSpeed * f.discrete.ts);
  constexpr int kFault = 50;
  RoadColumns road(4, 41);
  for (int k = 0; k < 90; ++k) {
    model::CornerVector w = front_road(k);
    if (k == kFault) w(0) = std::nan("");
    road.colwise() = w;
    preview.push(w);
    if (k == kFault || !preview.predict(kSpeed, w, road)) continue;
    // Independently: the front's road of `back` periods ago, the faulty period holding the one before.
    auto front_then = [&](double back) -> Eigen::Vector2d {
      const double kk = k - back;
      const auto i = static_cast<int>(std::floor(kk));
      auto at = [](int period) -> Eigen::Vector2d {
        return front_road(period == kFault ? kFault - 1 : period).head<2>();
      };
      return (1.0 - (kk - i)) * at(i) + (kk - i) * at(i + 1);
    };
    for (Eigen::Index j = 1; j < road.cols(); ++j) {
      const double jd = static_cast<double>(j);
      const Eigen::Vector2d expected = w.tail<2>() +
                                       (jd < delay ? front_then(delay - jd) : Eigen::Vector2d(w.head<2>())) -
                                       front_then(delay);
      ASSERT_LT((road.col(j).tail<2>() - expected).cwiseAbs().maxCoeff(), 1e-12) << k << " " << j;
    }
  }
}

TEST(WheelbasePreview, RefusesAWheelbaseOrPeriodThatIsNotPositive) {
  EXPECT_THROW(WheelbasePreview(0.0, 0.005), std::invalid_argument);
  EXPECT_THROW(WheelbasePreview(std::nan(""), 0.005), std::invalid_argument);
  EXPECT_THROW(WheelbasePreview(2.7, -0.005), std::invalid_argument);
  EXPECT_THROW(WheelbasePreview(2.7, std::numeric_limits<double>::infinity()), std::invalid_argument);
}

/// Drives a law with the front road above at kSpeed, and checks the road it predicts with each period; the
/// state estimate fails at one period (the law falls back) and the history keeps its time base through it.
void check_law(const SedanFixture& f, Controller& law, const std::function<RoadColumns()>& road_sequence) {
  const model::StateVector x = f.passive_state_after_step(30);
  model::StateVector faulty = x;
  faulty(3) = std::nan("");
  constexpr int kFault = 45;
  const double delay = f.car.parameters().wheelbase() / (kSpeed * f.discrete.ts);
  for (int k = 0; k < 80; ++k) {
    const model::CornerVector w = front_road(k);
    const ControllerInput in{k * f.discrete.ts, nullptr, k == kFault ? &faulty : &x, &w, kSpeed, nullptr};
    const testing::AllocationCounter counter;
    const DampingCommand c = law.compute(in);
    ASSERT_EQ(counter.allocations(), 0u) << k;
    ASSERT_EQ(c.fallback, k == kFault) << k;
    if (k != kFault && k + 1 > delay) expect_rear_follows_the_front(road_sequence(), k, delay);
  }
}

TEST(WheelbasePreview, LpvMpcPredictsTheRearRoadFromTheFront) {
  SedanFixture f;
  LpvMpcSettings s = testing::slides_lpv_mpc();
  s.cost.horizon = 40;
  s.cost.input_blocks = 8;
  s.preview = RoadPreviewKind::wheelbase;
  LpvMpc mpc(f.car, f.discrete, s);
  check_law(f, mpc, [&] { return RoadColumns(mpc.road_sequence()); });
}

TEST(WheelbasePreview, NmpcPredictsTheRearRoadFromTheFront) {
  SedanFixture f;
  NonlinearMpcSettings s = nmpc_settings(f.car.parameters());
  s.horizon = 40;
  s.preview = RoadPreviewKind::wheelbase;
  NonlinearMpc mpc(f.car, f.discrete.ts, s);
  check_law(f, mpc, [&] { return RoadColumns(mpc.road_sequence()); });
}

}  // namespace
}  // namespace semiactive::control
