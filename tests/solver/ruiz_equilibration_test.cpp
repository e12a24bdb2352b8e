#include "ruiz_equilibration.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "random_ocp_qp.hpp"

namespace semiactive::solver {
namespace {

using detail::RuizEquilibration;

RuizEquilibration scales_of(const OcpQp& qp) {
  RuizEquilibration e(qp.dims.nx, qp.dims.nu);
  e.update_bound_scales(qp);
  e.compute(qp);
  return e;
}

TEST(RuizEquilibration, ScalesFollowAChangeOfUnits) {
  // The scales of the problem in new units must be those of the old ones divided by the units, and the
  // objective scale the same: within a factor of two, as the passes stop once every norm is within 1.5 of
  // one and the scales are rounded to powers of two (units from 2^-14 to 2^20 here).
  for (const bool bounded : {false, true}) {
    const QpDimensions d{8, 6, 3};
    testing::RandomQpOptions o;
    o.input_bounds = o.state_bounds = bounded;
    const OcpQp qp = testing::random_ocp_qp(d, 17, o);
    Eigen::VectorXd input_unit(3), state_unit(6);
    input_unit << std::ldexp(1.0, -14), std::ldexp(1.0, 10), 1.0;
    state_unit << std::ldexp(1.0, 8), 1.0, std::ldexp(1.0, -6), 1.0, std::ldexp(1.0, 20), std::ldexp(1.0, -2);
    const OcpQp other = testing::in_state_units(testing::in_input_units(qp, input_unit), state_unit);
    const RuizEquilibration a = scales_of(qp), b = scales_of(other);
    auto within_factor_two = [](const Eigen::VectorXd& x, const Eigen::VectorXd& y) {
      return (x.cwiseQuotient(y).array().log2().abs() <= 1.0).all();
    };
    EXPECT_TRUE(within_factor_two(b.input_scale().cwiseProduct(input_unit), a.input_scale())) << bounded;
    EXPECT_TRUE(within_factor_two(b.state_scale().cwiseProduct(state_unit), a.state_scale())) << bounded;
    EXPECT_LE(std::abs(std::log2(b.cost_scale() / a.cost_scale())), 2.0) << bounded;
    EXPECT_LT(a.passes(), RuizEquilibration::kMaxPasses);
  }
}

TEST(RuizEquilibration, RoundingLevelEntriesDoNotMoveTheScales) {
  // Output weights of rank 2 (exact zeros in Q), then 1e-34 .. 1e-30 of the largest entry where the zeros
  // were: a scale from a single small entry would move by 1e15; the equilibration must not move at all.
  const QpDimensions d{10, 14, 4};
  OcpQp qp = testing::suspension_like_qp(d, 5);
  std::mt19937 g(3);
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(2, 14);
  C.leftCols(4) = testing::random_matrix(g, 2, 4);
  for (auto& Q : qp.Q) Q = 1e4 * C.transpose() * C;
  OcpQp noisy = qp;
  testing::add_rounding_level_entries(noisy, g);
  const RuizEquilibration a = scales_of(qp), b = scales_of(noisy);
  EXPECT_EQ(a.state_scale(), b.state_scale());
  EXPECT_EQ(a.input_scale(), b.input_scale());
  EXPECT_EQ(a.cost_scale(), b.cost_scale());
}

}  // namespace
}  // namespace semiactive::solver
