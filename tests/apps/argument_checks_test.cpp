#include "../../apps/semiactive/argument_checks.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace semiactive::apps {
namespace {

TEST(ArgumentChecks, ControllerNamesMustBeKnownNonEmptyAndDistinct) {
  EXPECT_NO_THROW(check_controller_names({"passive", "skyhook"}, "--controllers"));
  EXPECT_THROW(check_controller_names({}, "--controllers"), std::invalid_argument);
  EXPECT_THROW(check_controller_names({"passive", ""}, "--controllers"), std::invalid_argument);
  EXPECT_THROW(check_controller_names({"lpv_mpc"}, "--controllers"), std::invalid_argument);
  EXPECT_THROW(check_controller_names({"skyhook", "skyhook"}, "--controllers"), std::invalid_argument);
}

}  // namespace
}  // namespace semiactive::apps
