#include "evaluation/io/process.h"

#include <gtest/gtest.h>

#include "evaluation/io/text_tools.h"
#include "tests/evaluation/test_files.h"

namespace pgt::eval {
namespace {

// A path with a newline, quotes, a backquote, $ and % reaches the program as one argument,
// untouched: nothing between the bench and the program reads it as a command.
TEST(Process, ArgumentsReachTheProgramVerbatim) {
  const auto dir = testing::scratch_dir("io", "verbatim");
  std::filesystem::create_directories(dir);
  const std::string hostile = "a b\n'c'\"d\"`id`$(id)%d;|&";
  const auto out = dir / "out.txt";
  EXPECT_EQ(wait_process(spawn_process({{"printf", "%s", hostile}, out, {}})), 0);
  EXPECT_EQ(read_file(out), hostile);
}

TEST(Process, ReportsExitCodesAndSignals) {
  EXPECT_EQ(wait_process(spawn_process({{"sh", "-c", "exit 3"}, {}, {}})), 3);
  EXPECT_EQ(wait_process(spawn_process({{"sh", "-c", "kill -TERM $$"}, {}, {}})), 128 + 15);
  EXPECT_TRUE(succeeds({"true"}));
  EXPECT_FALSE(succeeds({"false"}));
  EXPECT_FALSE(succeeds({"pgt-no-such-program"}));
}

TEST(Process, StdoutAndStderrIntoOneFile) {
  const auto dir = testing::scratch_dir("io", "both");
  std::filesystem::create_directories(dir);
  const auto log = dir / "log.txt";
  EXPECT_EQ(wait_process(spawn_process({{"sh", "-c", "echo out; echo err >&2"}, log, log})), 0);
  EXPECT_EQ(read_file(log), "out\nerr\n");
}

TEST(Process, AMissingToolIsOneClearLine) {
  const auto dir = testing::scratch_dir("io", "missing");
  std::filesystem::create_directories(dir);
  try {
    run_tool({"pgt-no-such-program", "x"}, dir / "log", "plots");
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "plots: pgt-no-such-program not found on PATH (install pgt-no-such-program)");
  }
  try {
    run_tool({"sh", "-c", "echo 'bad input' >&2; exit 4"}, dir / "log", "plots");
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "plots: sh failed (exit 4): bad input");
  }
}

TEST(Process, ALogThatCannotBeWrittenIsTheCallersError) {
  EXPECT_THROW(spawn_process({{"true"}, "/proc/no/such/dir/log", {}, {}}), std::runtime_error);
}

}  // namespace
}  // namespace pgt::eval
