// The limit against an independent solve of the same problem: IPOPT on the commands (single shooting,
// L-BFGS), on a short run where both can be driven to tight tolerances.
#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <sstream>

#include "ipopt_limit_reference.hpp"
#include "limit_fixture.hpp"
#include "semiactive/limit/clairvoyant_limit.hpp"

namespace semiactive::limit {
namespace {

using testing::class_c;

std::string scientific(double v) {
  std::ostringstream out;
  out << std::scientific << std::setprecision(2) << v;
  return out.str();
}
using testing::PlantOf;

const char* name(ComfortWeighting w) {
  return w == ComfortWeighting::flat ? "flat" : "wk";
}

/// The ideal damper: its force is smooth in the state (the ER damper's projection onto the dissipative set
/// makes its force jump where the deflection rate changes sign, so differences there straddle a jump).
TEST(LimitObjective, GradientMatchesFiniteDifferencesOfTheTrueObjective) {
  for (const ComfortWeighting w : {ComfortWeighting::flat, ComfortWeighting::wk}) {
    SCOPED_TRACE(name(w));
    const sim::Scenario s = class_c(0.3, sim::DamperKind::ideal, 0.01);
    const PlantOf f(s);
    const LimitObjective objective(f.plant, s.steps(), w, 20.0);
    const std::vector<model::CornerVector> u = testing::random_commands(s.steps(), f.plant.bounds(), 9, 3);
    double J = 0.0;
    const std::vector<model::CornerVector> g = objective_gradient(f.plant, objective, u, &J);
    EXPECT_NEAR(J, simulate(f.plant, objective, u).cost, 1e-14 * J);
    double largest = 0.0;
    // The last periods included: W_k's last input is the run's last a_end (the terminal residual).
    for (std::size_t k = 0; k < u.size(); k += k + 6 < u.size() ? 5 : 1) {
      for (int c = 0; c < 4; ++c) {
        std::vector<model::CornerVector> up = u, down = u;
        up[k](c) += 1e-2;
        down[k](c) -= 1e-2;
        const double fd =
            (simulate(f.plant, objective, up).cost - simulate(f.plant, objective, down).cost) / 2e-2;
        EXPECT_NEAR(g[k](c), fd, 1e-5 * std::fabs(fd) + 1e-12) << "k " << k << " corner " << c;
        largest = std::max(largest, std::fabs(fd));
      }
    }
    EXPECT_GT(largest, 0.0);
  }
}

TEST(ClairvoyantLimit, AgreesWithAnIpoptSolveOfTheSameProblemOnAShortRun) {
  for (const ComfortWeighting w : {ComfortWeighting::wk, ComfortWeighting::flat}) {
    for (const auto& [kind, tau] :
         {std::pair{sim::DamperKind::ideal, 0.01}, std::pair{sim::DamperKind::ideal, 0.0}}) {
      SCOPED_TRACE(std::string(name(w)) + " tau " + std::to_string(tau));
      const sim::Scenario s = class_c(0.1, kind, tau);
      const PlantOf f(s);
      const std::vector<model::CornerVector> start(static_cast<std::size_t>(s.steps()),
                                                   f.plant.bounds().nominal);
      LimitSettings settings;
      settings.comfort_weighting = w;
      settings.tyre_load_weight = 10.0;
      settings.max_iterations = 200;
      settings.tolerance = 1e-13;
      settings.min_radius = 1e-6;
      const LimitResult scp = improve(f.plant, start, settings);
      const LimitObjective objective(f.plant, s.steps(), w, 10.0);
      const testing::IpoptLimit ipopt = testing::solve_limit_with_ipopt(f.plant, objective, start);
      ASSERT_TRUE(ipopt.solved) << "IPOPT status " << ipopt.status;
      EXPECT_NEAR(scp.info.cost, ipopt.cost, 1e-6 * ipopt.cost)
          << scp.info.stop << " after " << scp.info.iterations;
      double largest = 0.0;
      for (std::size_t k = 0; k < start.size(); ++k)
        largest = std::max(largest, (scp.commands[k] - ipopt.commands[k]).cwiseAbs().maxCoeff());
      // The commands agree less tightly than the cost: without the valve's lag a command acts only through
      // the deflection rate of its own period, so where that rate is small the cost is flat in it and two
      // optima may differ there: the commands are compared with the lag, the cost in both cases.
      if (tau > 0.0) {
        EXPECT_LT(largest, 5e-3 * (f.plant.bounds().c_max - f.plant.bounds().c_min))
            << "largest command difference";
      }
      RecordProperty(std::string(name(w)) +
                         (tau > 0.0 ? "_relative_cost_difference_lag" : "_relative_cost_difference_lag_free"),
                     scientific(std::fabs(scp.info.cost / ipopt.cost - 1.0)));
    }
  }
}

}  // namespace
}  // namespace semiactive::limit
