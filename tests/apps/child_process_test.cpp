#include "../../apps/semiactive/child_process.hpp"

#include <gtest/gtest.h>

#include <csignal>

namespace semiactive::apps {
namespace {

TEST(ChildProcess, TellsAMissingProgramFromAFailureAndASignal) {
  const ChildResult missing = run_child({"/no/such/interpreter", "-c", "pass"});
  EXPECT_EQ(missing.outcome, ChildResult::Outcome::not_started);
  EXPECT_NE(missing.describe().find("could not be started"), std::string::npos) << missing.describe();
  const ChildResult failed = run_child({"sh", "-c", "exit 3"});
  EXPECT_EQ(failed.outcome, ChildResult::Outcome::exited);
  EXPECT_EQ(failed.code, 3);
  EXPECT_FALSE(failed.succeeded());
  const ChildResult stopped = run_child({"sh", "-c", "kill -INT $$"});
  EXPECT_EQ(stopped.outcome, ChildResult::Outcome::signalled);
  EXPECT_EQ(stopped.code, SIGINT);
  EXPECT_TRUE(run_child({"true"}).succeeded());
  // A shell metacharacter in an argument is an argument, not a command.
  EXPECT_TRUE(run_child({"test", "a;false", "=", "a;false"}, true).succeeded());
}

}  // namespace
}  // namespace semiactive::apps
