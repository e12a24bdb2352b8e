#include "semiactive/model/modal_analysis.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>

#include "sedan.hpp"

namespace semiactive::model {
namespace {

double hz(double stiffness, double inertia) {
  return std::sqrt(stiffness / inertia) / (2 * std::numbers::pi);
}

TEST(ModalAnalysis, ModesAreNamedAndCloseToTheDecoupledApproximations) {
  const VehicleParameters p = testing::sedan_parameters();
  const std::vector<Mode> modes = passive_modes(FullCarModel(p));
  ASSERT_EQ(modes.size(), 7u);
  std::map<std::string, double> f;
  for (const Mode& m : modes) f[m.name] = m.frequency_hz;
  ASSERT_TRUE(f.contains("heave") && f.contains("roll") && f.contains("pitch"));

  // Spring and tyre in series carry the body.
  auto series = [](const AxleParameters& a) {
    return a.spring_stiffness * a.tyre_stiffness / (a.spring_stiffness + a.tyre_stiffness);
  };
  const double kf = series(p.front), kr = series(p.rear);
  // Heave and pitch couple through lf kf != lr kr: allow 10 %.
  EXPECT_NEAR(f["heave"], hz(2 * (kf + kr), p.sprung_mass), 0.10 * f["heave"]);
  EXPECT_NEAR(f["pitch"], hz(2 * (kf * p.lf * p.lf + kr * p.lr * p.lr), p.pitch_inertia), 0.10 * f["pitch"]);
  EXPECT_NEAR(f["roll"], hz(2 * (kf * p.tf * p.tf + kr * p.tr * p.tr), p.roll_inertia), 0.05 * f["roll"]);
  const double front_hop = hz(p.front.spring_stiffness + p.front.tyre_stiffness, p.front.unsprung_mass);
  const double rear_hop = hz(p.rear.spring_stiffness + p.rear.tyre_stiffness, p.rear.unsprung_mass);
  EXPECT_NEAR(f["wheel hop (front, bounce)"], front_hop, 0.03 * front_hop);
  EXPECT_NEAR(f["wheel hop (rear, tramp)"], rear_hop, 0.03 * rear_hop);
  // The field's rule of thumb: body modes 1-1.5 Hz, wheel hop 10-12 Hz, all damped.
  for (const Mode& m : modes) {
    EXPECT_GT(m.damping_ratio, 0.1) << m.name;
    EXPECT_LT(m.damping_ratio, 1.0) << m.name;
  }
}

}  // namespace
}  // namespace semiactive::model
