#include "semiactive/run/run_files.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>

namespace semiactive::run {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

TEST(RunFiles, FindsEveryNonFiniteResult) {
  nlohmann::json j = {{"metrics", {{"rms", 0.3}, {"peak", std::numeric_limits<double>::quiet_NaN()}}},
                      {"series", {1.0, std::numeric_limits<double>::infinity(), 2.0}},
                      {"name", "passive"},
                      {"count", 3}};
  EXPECT_THAT(non_finite_fields(j), ElementsAre("metrics.peak", "series[1]"));
  // What a file read back holds: nlohmann wrote the NaN as null.
  const nlohmann::json reread = nlohmann::json::parse(j.dump());
  EXPECT_THAT(non_finite_fields(reread), ElementsAre("metrics.peak", "series[1]"));
  try {
    require_finite_results(j, "slides-bumps / passive");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("slides-bumps / passive: results are not finite"));
  }
  j["metrics"]["peak"] = 1.0;
  j["series"][1] = 0.0;
  EXPECT_TRUE(non_finite_fields(j).empty());
  EXPECT_NO_THROW(require_finite_results(j, "ok"));
}

}  // namespace
}  // namespace semiactive::run
