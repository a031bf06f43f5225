#include "evaluation/io/process.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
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

// File actions of posix_spawn, destroyed on every exit path.
class FileActions {
 public:
  FileActions() { ::posix_spawn_file_actions_init(&actions_); }
  ~FileActions() { ::posix_spawn_file_actions_destroy(&actions_); }
  FileActions(const FileActions&) = delete;
  FileActions& operator=(const FileActions&) = delete;
  posix_spawn_file_actions_t* get() { return &actions_; }

 private:
  posix_spawn_file_actions_t actions_;
};

void redirect(FileActions& actions, int fd, const fs::path& file) {
  const std::string path = file.empty() ? "/dev/null" : file.string();
  const int flags = file.empty() ? O_WRONLY : O_WRONLY | O_CREAT | O_TRUNC;
  if (::posix_spawn_file_actions_addopen(actions.get(), fd, path.c_str(), flags, 0644) != 0)
    throw std::runtime_error(path + ": cannot open for a child process");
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
  FileActions actions;
  if (::posix_spawn_file_actions_addopen(actions.get(), STDIN_FILENO, "/dev/null", O_RDONLY, 0) != 0)
    throw std::runtime_error("/dev/null: cannot open for a child process");
  redirect(actions, STDOUT_FILENO, spec.stdout_file);
  if (!spec.stderr_file.empty() && spec.stderr_file == spec.stdout_file) {
    ::posix_spawn_file_actions_adddup2(actions.get(), STDOUT_FILENO, STDERR_FILENO);
  } else {
    redirect(actions, STDERR_FILENO, spec.stderr_file);
  }
  if (!spec.cwd.empty() && ::posix_spawn_file_actions_addchdir_np(actions.get(), spec.cwd.c_str()) != 0)
    throw std::runtime_error(spec.cwd.string() + ": cannot change into it for a child process");
  std::vector<char*> argv;
  std::vector<std::string> args = spec.argv;  // posix_spawn takes char*, not const char*
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int error = ::posix_spawnp(&pid, argv[0], actions.get(), nullptr, argv.data(), environ);
  if (error == ENOENT) throw std::runtime_error(spec.argv[0] + " not found on PATH (install " + spec.argv[0] + ")");
  if (error != 0) throw std::runtime_error(spec.argv[0] + ": cannot start: " + std::strerror(error));
  return pid;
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
extern "C" void note_signal(int signal) { g_signal = signal; }

// SIGINT and SIGTERM noted (not fatal) while it lives; the previous handlers restored after.
class SignalGuard {
 public:
  SignalGuard() {
    g_signal = 0;
    struct sigaction action {};
    action.sa_handler = note_signal;
    sigemptyset(&action.sa_mask);
    ::sigaction(SIGINT, &action, &old_int_);
    ::sigaction(SIGTERM, &action, &old_term_);
  }
  ~SignalGuard() {
    ::sigaction(SIGINT, &old_int_, nullptr);
    ::sigaction(SIGTERM, &old_term_, nullptr);
  }
  SignalGuard(const SignalGuard&) = delete;
  SignalGuard& operator=(const SignalGuard&) = delete;

 private:
  struct sigaction old_int_ {}, old_term_ {};
};

}  // namespace

void run_parallel(std::size_t count, int parallel, const std::function<pid_t(std::size_t)>& start,
                  const std::function<void(std::size_t, int, double, int)>& finished) {
  using Clock = std::chrono::steady_clock;
  struct Running {
    pid_t pid;
    std::size_t job;
    Clock::time_point start;
  };
  const SignalGuard guard;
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
