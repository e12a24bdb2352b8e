#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "semiactive/damper/er_damper.hpp"
#include "semiactive/damper/ideal_damper.hpp"
#include "semiactive/io/vehicle_file.hpp"

namespace semiactive::damper {
namespace {

model::DampingBounds sedan_bounds() {
  return model::DampingBounds::of(io::load_vehicle(io::data_directory() / "vehicles" / "sedan.toml"));
}

// Property: whatever sequence of commands (inside, outside the bounds, NaN, infinite), the damper
// force never injects power: F * z_def_dot >= 0, and the damping in force stays inside the bounds.
template <class Damper>
void check_dissipative(Damper& d, const model::DampingBounds& b, std::uint64_t seed) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> command(-2000.0, 8000.0), rate(-1.5, 1.5), deflection(-0.1, 0.1);
  const double specials[] = {std::nan(""), INFINITY, -INFINITY, -1e9, 1e12, 0.0};
  for (int k = 0; k < 20000; ++k) {
    model::CornerVector c;
    for (int i = 0; i < 4; ++i) c(i) = (k % 17 == 0) ? specials[(k / 17 + i) % 6] : command(random);
    d.command(c);
    d.advance(0.001);
    model::CornerVector z, v;
    for (int i = 0; i < 4; ++i) {
      z(i) = deflection(random);
      v(i) = rate(random);
    }
    const model::CornerVector f = d.force(z, v);
    for (int i = 0; i < 4; ++i) {
      ASSERT_TRUE(std::isfinite(f(i)));
      ASSERT_GE(f(i) * v(i), 0.0) << "step " << k << " corner " << i;
      ASSERT_GE(d.damping()(i), b.c_min - 1e-9);
      ASSERT_LE(d.damping()(i), b.c_max + 1e-9);
    }
  }
}

TEST(IdealDamper, IsDissipativeForAnyCommandSequence) {
  const model::DampingBounds b = sedan_bounds();
  IdealDamper lagged(b, 0.01), instant(b, 0.0);
  check_dissipative(lagged, b, 1);
  check_dissipative(instant, b, 2);
}

TEST(ErDamper, IsDissipativeForAnyCommandSequence) {
  const model::DampingBounds b = sedan_bounds();
  ErDamperSettings s;
  s.k0 = 2000.0;  // a stiffness part that alone would push
  ErDamper d(b, 0.01, s);
  check_dissipative(d, b, 3);
}

TEST(IdealDamper, CountsAndClampsCommandsOutsideTheBounds) {
  const model::DampingBounds b = sedan_bounds();
  IdealDamper d(b, 0.0);
  EXPECT_EQ(d.command(model::CornerVector(100.0, 5000.0, std::nan(""), 1000.0)), 3);
  EXPECT_DOUBLE_EQ(d.damping()(0), b.c_min);
  EXPECT_DOUBLE_EQ(d.damping()(1), b.c_max);
  EXPECT_DOUBLE_EQ(d.damping()(2), b.nominal(2));  // NaN: nominal
  EXPECT_DOUBLE_EQ(d.damping()(3), 1000.0);
  EXPECT_EQ(d.force(model::CornerVector::Zero(), model::CornerVector::Constant(0.1))(3), 100.0);
}

TEST(IdealDamper, FollowsItsCommandThroughAFirstOrderLag) {
  const model::DampingBounds b = sedan_bounds();
  const double tau = 0.02;
  IdealDamper d(b, tau);
  const model::CornerVector start = d.damping();
  d.command(model::CornerVector::Constant(b.c_max));
  for (int k = 0; k < 20; ++k) d.advance(0.001);  // one time constant
  for (int i = 0; i < 4; ++i) {
    const double expected = b.c_max + (start(i) - b.c_max) * std::exp(-1.0);
    EXPECT_NEAR(d.damping()(i), expected, 1e-9);
  }
}

TEST(ErDamper, DutyCycleMapReproducesTheCommandedDampingAtTheReferenceRate) {
  const model::DampingBounds b = sedan_bounds();
  ErDamperSettings s;
  s.k1 = 0.0;
  ErDamper d(b, 0.0, s);
  for (double c : {400.0, 1290.0, 2500.0}) {
    d.command(model::CornerVector::Constant(c));
    const double f = d.force(model::CornerVector::Zero(), model::CornerVector::Constant(s.reference_rate))(0);
    EXPECT_NEAR(f / s.reference_rate, c, 1e-9 * c);
    EXPECT_GE(d.duty_cycle()(0), 0.0);
    EXPECT_LE(d.duty_cycle()(0), 1.0);
  }
  // The force saturates: doubling a large rate adds only the viscous part.
  d.command(model::CornerVector::Constant(b.c_max));
  const double f1 = d.force(model::CornerVector::Zero(), model::CornerVector::Constant(0.5))(0);
  const double f2 = d.force(model::CornerVector::Zero(), model::CornerVector::Constant(1.0))(0);
  EXPECT_NEAR(f2 - f1, s.c0 * 0.5, 0.01 * f1);
}

}  // namespace
}  // namespace semiactive::damper
