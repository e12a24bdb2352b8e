#include "semiactive/catalogue/controller_factory.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "../control/mpc_test_support.hpp"
#include "semiactive/realtime_catalogue/realtime_laws.hpp"

namespace semiactive::catalogue {
namespace {

using realtime_catalogue::ControllerInfo;
using realtime_catalogue::make_realtime_controller;
using realtime_catalogue::realtime_controller_catalogue;
using ::testing::HasSubstr;
using testing::ParsedSettings;
using testing::SedanFixture;

std::vector<std::string> names(const std::vector<ControllerInfo>& list) {
  std::vector<std::string> n;
  for (const ControllerInfo& info : list) n.push_back(info.name);
  return n;
}

TEST(Catalogue, EveryLawIsTheRealTimeLawsThenOptimalMpcAndReplay) {
  std::vector<std::string> expected = names(realtime_controller_catalogue());
  EXPECT_GE(expected.size(), 10u);
  EXPECT_EQ(std::count(expected.begin(), expected.end(), "optimal-mpc"), 0);
  expected.push_back("optimal-mpc");
  expected.push_back("replay");
  EXPECT_EQ(names(controller_catalogue()), expected);
}

TEST(Catalogue, EachEntrySaysItsRelativeCostAndWhetherItsRunsMayOverlap) {
  const std::optional<ControllerInfo> optimal = find_controller("optimal-mpc");
  const std::optional<ControllerInfo> lpv = find_controller("lpv-mpc");
  const std::optional<ControllerInfo> skyhook = find_controller("skyhook");
  ASSERT_TRUE(optimal && lpv && skyhook);
  EXPECT_TRUE(optimal->serialised);  // IPOPT with MUMPS need not be re-entrant
  EXPECT_FALSE(lpv->serialised);
  EXPECT_FALSE(skyhook->serialised);
  EXPECT_GT(optimal->relative_cost, lpv->relative_cost);
  EXPECT_GT(lpv->relative_cost, skyhook->relative_cost);
  EXPECT_EQ(skyhook->relative_cost, 1.0);
  EXPECT_FALSE(find_controller("no-such-law"));
}

TEST(Catalogue, TheRealTimeCatalogueRefusesTheOfflineLaw) {
  const SedanFixture f;
  try {
    make_realtime_controller("optimal-mpc", f.context);
    FAIL() << "the real-time catalogue built optimal-mpc";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("unknown controller 'optimal-mpc' (the real-time laws: passive"));
  }
  try {
    make_controller("no-such-law", f.context);
    FAIL() << "built an unknown law";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("(known: passive"));
    EXPECT_THAT(e.what(), HasSubstr("optimal-mpc, replay)"));
  }
}

TEST(Catalogue, BothCataloguesBuildTheSameRealTimeLaw) {
  // A real-time law by either catalogue, from the same table: the same commands on the same states.
  const SedanFixture f;
  ParsedSettings a("horizon = 8\n"), b("horizon = 8\n");
  auto by_all = make_controller("lpv-mpc", f.context, &a.table);
  auto by_realtime = make_realtime_controller("lpv-mpc", f.context, &b.table);
  const model::CornerVector w = f.step_road();
  const model::MeasurementVector y = model::MeasurementVector::Zero();
  for (int steps = 5; steps <= 40; steps += 5) {
    const model::StateVector x = f.passive_state_after_step(steps);
    const control::ControllerInput input{0.005 * steps, &y, &x, &w};
    const control::DampingCommand one = by_all->compute(input), other = by_realtime->compute(input);
    EXPECT_EQ(one.damping, other.damping) << "after " << steps << " steps";
    EXPECT_FALSE(one.fallback);
  }
  // Both finish the table: a key no law reads is an error by either.
  ParsedSettings typo("horizon_typo = 3\n");
  EXPECT_THROW(make_realtime_controller("lpv-mpc", f.context, &typo.table), std::invalid_argument);
}

}  // namespace
}  // namespace semiactive::catalogue
