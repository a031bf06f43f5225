#include "evaluation/io/process.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <chrono>
#include <csignal>
#include <thread>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include "evaluation/io/text_tools.h"

extern char** environ;

namespace pgt::eval {
namespace {

namespace fs = std::filesystem;

int status_code(int status) { return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status); }

// What the child reports through its pipe when it fails before exec: the step and errno.
enum class ChildStep : int { open_stdin = 1, open_stdout, open_stderr, dup, chdir, exec, parent_gone };
struct ChildFailure {
  int step;
  int error;
};

// argv[0] as posix_spawnp finds it: a path as given, else the first executable regular file of
// that name in $PATH (unset: /bin:/usr/bin; an empty entry: the current folder). Empty: none.
std::string find_program(const std::string& name) {
  if (name.find('/') != std::string::npos) return name;
  const char* env = std::getenv("PATH");
  const std::string path = env ? env : "/bin:/usr/bin";
  std::size_t start = 0;
  while (true) {
    const std::size_t colon = path.find(':', start);
    const std::string dir = path.substr(start, colon == std::string::npos ? std::string::npos : colon - start);
    const std::string candidate = (dir.empty() ? std::string(".") : dir) + "/" + name;
    struct stat st {};
    if (::stat(candidate.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(candidate.c_str(), X_OK) == 0) return candidate;
    if (colon == std::string::npos) return {};
    start = colon + 1;
  }
}

// In the forked child, before exec: async-signal-safe calls only (no allocation).
[[noreturn]] void child_fail(int pipe_fd, ChildStep step) {
  const ChildFailure f{static_cast<int>(step), errno};
  [[maybe_unused]] const ssize_t n = ::write(pipe_fd, &f, sizeof f);
  ::_exit(127);
}

void child_open(int pipe_fd, ChildStep step, int fd, const char* path, int flags) {
  const int opened = ::open(path, flags, 0644);
  if (opened < 0) child_fail(pipe_fd, step);
  if (opened != fd) {
    if (::dup2(opened, fd) < 0) child_fail(pipe_fd, ChildStep::dup);
    ::close(opened);
  }
}

}  // namespace

pid_t spawn_process(const ProcessSpec& spec) {
  if (spec.argv.empty() || spec.argv[0].empty()) throw std::runtime_error("spawn_process: no program given");
  // The log files are opened here first, so a folder that cannot take them is this process's error.
  for (const fs::path& f : {spec.stdout_file, spec.stderr_file}) {
    if (f.empty()) continue;
    const int fd = ::open(f.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) throw std::runtime_error(f.string() + ": cannot write: " + std::strerror(errno));
    ::close(fd);
  }
  const std::string program = find_program(spec.argv[0]);
  if (program.empty()) throw std::runtime_error(spec.argv[0] + " not found on PATH (install " + spec.argv[0] + ")");
  // Everything the child needs, made before fork: the child may not allocate.
  const std::string out_path = spec.stdout_file.empty() ? "/dev/null" : spec.stdout_file.string();
  const std::string err_path = spec.stderr_file.empty() ? "/dev/null" : spec.stderr_file.string();
  const int out_flags = spec.stdout_file.empty() ? O_WRONLY : O_WRONLY | O_CREAT | O_TRUNC;
  const int err_flags = spec.stderr_file.empty() ? O_WRONLY : O_WRONLY | O_CREAT | O_TRUNC;
  const bool err_is_out = !spec.stderr_file.empty() && spec.stderr_file == spec.stdout_file;
  const std::string cwd = spec.cwd.string();
  std::vector<std::string> args = spec.argv;
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  // A script without "#!" runs under /bin/sh, as posix_spawnp and execvp run it.
  std::string shell = "/bin/sh", script = program;
  std::vector<char*> sh_argv = {shell.data(), script.data()};
  for (std::size_t i = 1; i < args.size(); ++i) sh_argv.push_back(args[i].data());
  sh_argv.push_back(nullptr);
  int report[2];
  if (::pipe2(report, O_CLOEXEC) != 0) throw std::runtime_error(spec.argv[0] + ": cannot start: " + std::strerror(errno));
  const pid_t parent = ::getpid();

  const pid_t pid = ::fork();
  if (pid < 0) {
    const int error = errno;
    ::close(report[0]);
    ::close(report[1]);
    throw std::runtime_error(spec.argv[0] + ": cannot start: " + std::strerror(error));
  }
  if (pid == 0) {
    // The child dies with the bench: SIGTERM when the thread that started it ends (a killed
    // suite, sweep or tune takes its pgt run children along, and they their gnuplot and ffmpeg).
    // A parent already gone before this line: nobody is left to wait for the child.
    ::close(report[0]);
    if (::prctl(PR_SET_PDEATHSIG, SIGTERM) != 0) child_fail(report[1], ChildStep::parent_gone);
    if (::getppid() != parent) {
      errno = ESRCH;
      child_fail(report[1], ChildStep::parent_gone);
    }
    child_open(report[1], ChildStep::open_stdin, STDIN_FILENO, "/dev/null", O_RDONLY);
    child_open(report[1], ChildStep::open_stdout, STDOUT_FILENO, out_path.c_str(), out_flags);
    if (err_is_out) {
      if (::dup2(STDOUT_FILENO, STDERR_FILENO) < 0) child_fail(report[1], ChildStep::dup);
    } else {
      child_open(report[1], ChildStep::open_stderr, STDERR_FILENO, err_path.c_str(), err_flags);
    }
    if (!cwd.empty() && ::chdir(cwd.c_str()) != 0) child_fail(report[1], ChildStep::chdir);
    ::execve(program.c_str(), argv.data(), environ);
    if (errno == ENOEXEC) ::execve(shell.c_str(), sh_argv.data(), environ);
    child_fail(report[1], ChildStep::exec);
  }
  ::close(report[1]);
  ChildFailure failure{};
  ssize_t got = 0;
  while ((got = ::read(report[0], &failure, sizeof failure)) < 0 && errno == EINTR) {
  }
  ::close(report[0]);
  if (got <= 0) return pid;  // exec closed the pipe: the program runs
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  const std::string why = std::strerror(failure.error);
  switch (static_cast<ChildStep>(failure.step)) {
    case ChildStep::open_stdin: throw std::runtime_error("/dev/null: cannot open for a child process");
    case ChildStep::open_stdout: throw std::runtime_error(out_path + ": cannot open for a child process: " + why);
    case ChildStep::open_stderr: throw std::runtime_error(err_path + ": cannot open for a child process: " + why);
    case ChildStep::chdir: throw std::runtime_error(cwd + ": cannot change into it for a child process: " + why);
    case ChildStep::exec:
      if (failure.error == ENOENT) throw std::runtime_error(spec.argv[0] + " not found on PATH (install " + spec.argv[0] + ")");
      break;
    default: break;
  }
  throw std::runtime_error(spec.argv[0] + ": cannot start: " + why);
}

int wait_process(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return 127;
  }
  return status_code(status);
}

std::optional<int> poll_process(pid_t pid) {
  int status = 0;
  const pid_t r = ::waitpid(pid, &status, WNOHANG);
  if (r == 0 || (r < 0 && errno == EINTR)) return std::nullopt;
  if (r < 0) return 127;
  return status_code(status);
}

void run_tool(const std::vector<std::string>& argv, const fs::path& log, const std::string& what, const fs::path& cwd) {
  const std::string tool = argv.empty() ? std::string("(nothing)") : argv[0];
  int code = 0;
  try {
    code = wait_process(spawn_process({argv, {}, log, cwd}));
  } catch (const std::exception& e) {
    throw std::runtime_error(what + ": " + e.what());
  }
  if (code == 0) return;
  std::string detail;
  std::error_code ec;
  if (fs::exists(log, ec)) {
    std::istringstream lines(read_file(log));
    std::string line;
    for (int n = 0; n < 4 && std::getline(lines, line);) {
      if (line.find_first_not_of(" \t^") == std::string::npos) continue;
      detail += (detail.empty() ? "" : " | ") + line;
      ++n;
    }
  }
  throw std::runtime_error(what + ": " + tool + " failed (exit " + std::to_string(code) + ")" +
                           (detail.empty() ? std::string() : ": " + detail));
}

namespace {

volatile std::sig_atomic_t g_signal = 0;
int g_guards = 0;  // InterruptGuards alive (main thread only)
struct sigaction g_old_int {}, g_old_term {};

// SIGINT or SIGTERM noted (the first one kept: a child of an interrupted suite gets the terminal's
// SIGINT and then its parent's SIGTERM, and must still clean up).
extern "C" void note_signal(int signal) {
  if (g_signal == 0) g_signal = signal;
}

}  // namespace

InterruptGuard::InterruptGuard() {
  if (g_guards++ > 0) return;
  g_signal = 0;
  struct sigaction action {};
  action.sa_handler = note_signal;
  sigemptyset(&action.sa_mask);
  ::sigaction(SIGINT, &action, &g_old_int);
  ::sigaction(SIGTERM, &action, &g_old_term);
}

InterruptGuard::~InterruptGuard() {
  if (--g_guards > 0) return;
  ::sigaction(SIGINT, &g_old_int, nullptr);
  ::sigaction(SIGTERM, &g_old_term, nullptr);
}

int interrupted() { return g_signal; }

void throw_if_interrupted(const std::string& what) {
  if (g_signal) throw std::runtime_error("interrupted by signal " + std::to_string(g_signal) + (what.empty() ? "" : "; " + what));
}

void run_parallel(std::size_t count, int parallel, const std::function<pid_t(std::size_t)>& start,
                  const std::function<void(std::size_t, int, double, int)>& finished) {
  using Clock = std::chrono::steady_clock;
  struct Running {
    pid_t pid;
    std::size_t job;
    Clock::time_point start;
  };
  const InterruptGuard guard;
  std::vector<Running> running;
  auto stop_all = [&] {
    for (const Running& r : running) ::kill(r.pid, SIGTERM);
    for (const Running& r : running) wait_process(r.pid);
    running.clear();
  };
  std::size_t next = 0;
  try {
    while (next < count || !running.empty()) {
      while (static_cast<int>(running.size()) < std::max(1, parallel) && next < count && !g_signal) {
        const std::size_t job = next++;
        running.push_back({start(job), job, Clock::now()});
      }
      if (g_signal) {
        const int signal = g_signal;
        stop_all();
        throw std::runtime_error("interrupted by signal " + std::to_string(signal) + "; running jobs were stopped");
      }
      bool reaped = false;
      for (std::size_t k = 0; k < running.size();) {
        const std::optional<int> code = poll_process(running[k].pid);
        if (!code) {
          ++k;
          continue;
        }
        const Running r = running[k];
        running.erase(running.begin() + static_cast<std::ptrdiff_t>(k));
        reaped = true;
        finished(r.job, *code, std::chrono::duration<double>(Clock::now() - r.start).count(), static_cast<int>(running.size()));
      }
      if (!reaped && !running.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  } catch (...) {
    stop_all();  // a start or a callback that throws leaves no child behind either
    throw;
  }
}

bool succeeds(const std::vector<std::string>& argv) {
  try {
    return wait_process(spawn_process({argv, {}, {}})) == 0;
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace pgt::eval
