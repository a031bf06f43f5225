#pragma once
// The one way the bench starts another program (gnuplot, ffmpeg, the Slurm tools, pgt itself for
// sweep and suite points): fork and execve with the arguments as a vector, never a shell line, so a
// path or a name is passed as one argument whatever characters it holds. Every child dies with the
// bench: it gets SIGTERM when its parent ends (PR_SET_PDEATHSIG), so a `pgt suite` killed with
// kill -9 leaves no `pgt run` behind to write into a rerun's folders.
#include <sys/types.h>

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace pgt::eval {

struct ProcessSpec {
  ProcessSpec(std::vector<std::string> args, std::filesystem::path out = {}, std::filesystem::path err = {},
              std::filesystem::path dir = {})
      : argv(std::move(args)), stdout_file(std::move(out)), stderr_file(std::move(err)), cwd(std::move(dir)) {}
  std::vector<std::string> argv;         // argv[0] is the program: a path, or a name looked up on PATH
  std::filesystem::path stdout_file;     // empty: /dev/null
  std::filesystem::path stderr_file;     // empty: /dev/null; the same path as stdout_file: both into one file
  std::filesystem::path cwd;             // empty: this process's; the log files are opened before the change
};

// Starts the program with stdin from /dev/null. Throws std::runtime_error naming the program when
// it cannot be started (not found on PATH, not executable) or a log file cannot be opened. Call it
// from a thread that outlives the child (the death signal follows the thread that forked).
pid_t spawn_process(const ProcessSpec& spec);

// The exit status of a started process: its exit code, or 128 + the signal that ended it.
// wait_process blocks; poll_process returns nullopt while it still runs.
int wait_process(pid_t pid);
std::optional<int> poll_process(pid_t pid);

// Runs a tool to the end with stdout discarded and stderr in `log`; throws std::runtime_error
// "<what>: <tool> failed (exit N): <first lines of its error output>" when it fails, or
// "<what>: <tool> not found on PATH (install <tool>)" when it cannot be started.
// cwd: the folder it runs in (empty: this process's).
void run_tool(const std::vector<std::string>& argv, const std::filesystem::path& log, const std::string& what,
              const std::filesystem::path& cwd = {});

// Runs `count` jobs, at most `parallel` at a time: start(i) spawns job i and returns its pid;
// finished(i, exit status, seconds, jobs still running) is called as each one ends. SIGINT and
// SIGTERM received meanwhile end every running job (SIGTERM, then reaped) and throw
// std::runtime_error("interrupted by signal N"): no child outlives an interrupted bench.
void run_parallel(std::size_t count, int parallel, const std::function<pid_t(std::size_t)>& start,
                  const std::function<void(std::size_t, int, double, int)>& finished);

// While one lives, SIGINT and SIGTERM are noted instead of ending the process, so that the code
// stops at a point of its choosing and cleans up (staging folders, children). Guards nest (the
// outermost installs and restores the handlers); main thread only.
class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;
};
// The signal noted since the outermost guard began (0: none).
int interrupted();
// Throws std::runtime_error("interrupted by signal N; <what>") when one was noted.
void throw_if_interrupted(const std::string& what = {});

// Whether `argv` runs and exits 0 (stdout and stderr discarded); false when it cannot start.
bool succeeds(const std::vector<std::string>& argv);

}  // namespace pgt::eval
