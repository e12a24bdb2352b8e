#include "semiactive/optimal/optimal_mpc.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "../control/mpc_test_support.hpp"
#include "semiactive/model/damping_bounds.hpp"

namespace semiactive::optimal {
namespace {

using control::DampingCommand;
using model::DampingBounds;
using testing::SedanFixture;

TEST(OptimalMpc, CommandIsDissipativeAndSolutionSatisfiesTheBilinearConstraints) {
  SedanFixture f;
  OptimalMpc mpc(f.car, f.discrete, OptimalMpcSettings{.cost = testing::slides_cost()});
  const DampingBounds b = DampingBounds::of(f.car.parameters());
  const model::CornerVector w = f.step_road(0.03);
  int solved = 0;
  for (int k : {5, 15, 30, 31, 32, 60}) {  // 30-32: warm started from the previous one
    const model::StateVector x = f.passive_state_after_step(k, 0.03);
    const DampingCommand c = mpc.compute({0.0, nullptr, &x, &w});
    for (int i = 0; i < 4; ++i) {
      EXPECT_TRUE(std::isfinite(c.damping(i)));
      EXPECT_GE(c.damping(i), b.c_min);
      EXPECT_LE(c.damping(i), b.c_max);
    }
    if (c.fallback) continue;
    ++solved;
    // The solution: c_min rho_j^2 <= F_j rho_j <= c_max rho_j^2 along its own predicted trajectory.
    const Eigen::VectorXd rho = mpc.predicted_deflection_rates();
    const Eigen::VectorXd& F = mpc.forces();
    const double scale = b.c_max * rho.squaredNorm() / static_cast<double>(rho.size());
    EXPECT_LE(mpc.max_dissipativity_violation(), 1e-6 * scale + 1e-9);
    for (Eigen::Index i = 0; i < F.size(); ++i) {
      EXPECT_GE(F(i) * rho(i), b.c_min * rho(i) * rho(i) - 1e-6 * scale - 1e-9);
      EXPECT_LE(F(i) * rho(i), b.c_max * rho(i) * rho(i) + 1e-6 * scale + 1e-9);
    }
    // The command realises the first force: F_0 = c rho_0 (rho_0 is the current deflection rate).
    const model::CornerVector rho0 = f.car.deflection_rate(x);
    for (int i = 0; i < 4; ++i)
      if (std::fabs(rho0(i)) > 1e-3) {
        EXPECT_NEAR(c.damping(i) * rho0(i), F(i), 1e-6 * std::fabs(F(i)) + 1e-6);
      }
  }
  EXPECT_GE(solved, 5);
}

TEST(OptimalMpc, NonFiniteEstimateFallsBackToNominal) {
  SedanFixture f;
  OptimalMpc mpc(f.car, f.discrete, OptimalMpcSettings{.cost = testing::slides_cost()});
  model::StateVector x = f.passive_state_after_step(20);
  x(10) = std::nan("");
  const model::CornerVector w = f.step_road();
  const DampingCommand c = mpc.compute({0.0, nullptr, &x, &w});
  EXPECT_TRUE(c.fallback);
  EXPECT_EQ(c.damping, DampingBounds::of(f.car.parameters()).nominal);
}

TEST(OptimalMpc, ZeroDeflectionRateGivesNominal) {
  SedanFixture f;
  OptimalMpc mpc(f.car, f.discrete, OptimalMpcSettings{.cost = testing::slides_cost()});
  const model::StateVector x = model::StateVector::Zero();
  const model::CornerVector w = model::CornerVector::Zero();
  const DampingCommand c = mpc.compute({0.0, nullptr, &x, &w});
  EXPECT_FALSE(c.fallback);
  EXPECT_EQ(c.damping, DampingBounds::of(f.car.parameters()).nominal);
}

}  // namespace
}  // namespace semiactive::optimal
