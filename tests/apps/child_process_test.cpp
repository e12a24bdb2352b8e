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

TEST(ChildProcess, SetsTheEnvironmentItIsGivenWithoutAShell) {
  // A value with a quote and a space reaches the child as it is: no shell text, no quoting.
  const std::string value = "/a b/it's";
  EXPECT_TRUE(run_child({"sh", "-c", "test \"$SEMIACTIVE_CHILD_TEST\" = \"$1\"", "sh", value}, true,
                        {"SEMIACTIVE_CHILD_TEST=" + value})
                  .succeeded());
  // The caller's own environment is kept beside it.
  EXPECT_TRUE(run_child({"sh", "-c", "test -n \"$PATH\""}, true, {"SEMIACTIVE_CHILD_TEST=x"}).succeeded());
}

TEST(ChildProcess, OutputIsReadLineByLineAndTheEndToldApart) {
  ChildOutput lines({"sh", "-c", "echo \"$GREETING\"; echo; printf 'last'; exit 4"},
                    {"GREETING=hello there"});
  ASSERT_TRUE(lines.started());
  std::string line;
  ASSERT_TRUE(lines.read_line(line));
  EXPECT_EQ(line, "hello there");
  ASSERT_TRUE(lines.read_line(line));
  EXPECT_EQ(line, "");
  ASSERT_TRUE(lines.read_line(line));
  EXPECT_EQ(line, "last");  // no newline at the end
  EXPECT_FALSE(lines.read_line(line));
  const ChildResult ended = lines.wait();
  EXPECT_EQ(ended.outcome, ChildResult::Outcome::exited);
  EXPECT_EQ(ended.code, 4);

  ChildOutput missing({"/no/such/interpreter", "-m", "x"});
  EXPECT_FALSE(missing.started());
  EXPECT_EQ(missing.not_started().outcome, ChildResult::Outcome::not_started);
  EXPECT_FALSE(missing.read_line(line));

  // Abandoned while it still writes: stopped, not left behind (the destructor would hang otherwise).
  { ChildOutput endless({"sh", "-c", "while true; do echo y; done"}); }
}

}  // namespace
}  // namespace semiactive::apps
