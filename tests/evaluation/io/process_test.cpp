#include "evaluation/io/process.h"

#include <gtest/gtest.h>

#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <thread>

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


TEST(Process, WorkingFolderScriptsWithoutShebangAndErrors) {
  const auto dir = testing::scratch_dir("io", "cwd");
  std::filesystem::create_directories(dir);
  const auto out = dir / "pwd.txt";
  EXPECT_EQ(wait_process(spawn_process({{"sh", "-c", "pwd"}, out, {}, dir})), 0);
  EXPECT_EQ(read_file(out), std::filesystem::canonical(dir).string() + "\n");
  // A script without "#!" runs under /bin/sh, as posix_spawnp ran it.
  const auto script = dir / "plain.sh";
  std::ofstream(script) << "echo plain \"$1\"\n";
  std::filesystem::permissions(script, std::filesystem::perms::owner_all);
  EXPECT_EQ(wait_process(spawn_process({{script.string(), "x y"}, out, {}})), 0);
  EXPECT_EQ(read_file(out), "plain x y\n");
  try {
    spawn_process({{"true"}, {}, {}, dir / "nowhere"});
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("nowhere: cannot change into it for a child process"), std::string::npos) << e.what();
  }
  EXPECT_THROW(spawn_process({{(dir / "none").string()}, {}, {}}), std::runtime_error);
}

// A child dies with the process that started it (PR_SET_PDEATHSIG): an intermediate process
// starts `sleep 60` and exits without waiting (as a pgt suite killed with kill -9); this test, made
// the orphans' reaper, sees the sleep end by SIGTERM at once.
TEST(Process, ChildrenDieWithTheirParent) {
  ASSERT_EQ(::prctl(PR_SET_CHILD_SUBREAPER, 1), 0);
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  const pid_t middle = ::fork();
  ASSERT_GE(middle, 0);
  if (middle == 0) {
    ::close(fds[0]);
    pid_t child = -1;
    try {
      child = spawn_process({{"sleep", "60"}, {}, {}});
    } catch (...) {
    }
    [[maybe_unused]] const ssize_t n = ::write(fds[1], &child, sizeof child);
    ::_exit(0);  // no wait: the parent is gone, killed
  }
  ::close(fds[1]);
  pid_t child = -1;
  ASSERT_EQ(::read(fds[0], &child, sizeof child), static_cast<ssize_t>(sizeof child));
  ::close(fds[0]);
  ASSERT_GT(child, 0);
  int status = 0;
  ASSERT_EQ(::waitpid(middle, &status, 0), middle);
  const auto start = std::chrono::steady_clock::now();
  pid_t reaped = 0;
  while ((reaped = ::waitpid(child, &status, WNOHANG)) == 0 && std::chrono::steady_clock::now() - start < std::chrono::seconds(10))
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  if (reaped == 0) ::kill(child, SIGKILL), ::waitpid(child, &status, 0);
  ::prctl(PR_SET_CHILD_SUBREAPER, 0);
  ASSERT_EQ(reaped, child) << "the child outlived its parent";
  EXPECT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(WTERMSIG(status), SIGTERM);
}

// SIGTERM under an InterruptGuard is noted, not fatal; nested guards share the note; the previous
// handler is back after the outermost.
TEST(Process, InterruptGuardNotesSignals) {
  {
    const InterruptGuard outer;
    EXPECT_EQ(interrupted(), 0);
    EXPECT_NO_THROW(throw_if_interrupted());
    {
      const InterruptGuard inner;
      ::raise(SIGTERM);
    }
    EXPECT_EQ(interrupted(), SIGTERM);  // the inner guard did not restore the default
    ::raise(SIGINT);
    EXPECT_EQ(interrupted(), SIGTERM);  // the first one is kept
    try {
      throw_if_interrupted("cleaned up");
      FAIL() << "expected an error";
    } catch (const std::runtime_error& e) {
      EXPECT_EQ(std::string(e.what()), "interrupted by signal 15; cleaned up");
    }
  }
  struct sigaction now {};
  ::sigaction(SIGTERM, nullptr, &now);
  EXPECT_EQ(now.sa_handler, SIG_DFL);
}

}  // namespace
}  // namespace pgt::eval
