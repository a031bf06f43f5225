#include "evaluation/sensor_cache/cache_store.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace pgt::eval {
namespace {

namespace fs = std::filesystem;

std::atomic<int> aside_counter{0};

// As sensor_cache.cpp names staging folders: '-', '/' and '.' of the host name as '_'.
std::string host_name() {
  char name[256] = {};
  ::gethostname(name, sizeof name - 1);
  std::string host = name;
  for (char& c : host)
    if (c == '-' || c == '/' || c == '.') c = '_';
  return host;
}

// Every regular file's size below dir (links not followed).
std::uint64_t folder_bytes(const fs::path& dir) {
  std::uint64_t bytes = 0;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(dir, fs::directory_options::skip_permission_denied, ec), end; !ec && it != end;
       it.increment(ec)) {
    std::error_code size_error;
    if (it->is_regular_file(size_error)) {
      const auto size = it->file_size(size_error);
      if (!size_error) bytes += size;
    }
  }
  return bytes;
}

// The manifest's frames when it reads whole and names `key` (sensor_cache.cpp writes it last).
std::optional<int> manifest_frames(const fs::path& recording, const std::string& key) {
  try {
    std::ifstream in(recording / "manifest.json");
    if (!in) return std::nullopt;
    const nlohmann::json m = nlohmann::json::parse(in);
    if (m.at("key").get<std::string>() != key) return std::nullopt;
    const auto& frames = m.at("frames");
    if (!frames.is_number_integer()) return std::nullopt;
    return frames.get<int>();
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

// "follow_leader.sumocfg, ego ego" or "generator crossing" from key.txt's lines.
std::string scenario_of(const fs::path& recording) {
  std::ifstream in(recording / "key.txt");
  std::string line, sumocfg, ego, generator;
  while (std::getline(in, line)) {
    // "param sim.ego = ego" (sensor_key_text), or "sim.ego ego".
    if (line.rfind("param ", 0) == 0) line = line.substr(6);
    if (const auto eq = line.find(" = "); eq != std::string::npos) line.replace(eq, 3, " ");
    auto value = [&](const std::string& name) { return line.rfind(name + " ", 0) == 0 ? line.substr(name.size() + 1) : std::string(); };
    if (auto v = value("sim.sumocfg"); !v.empty()) sumocfg = v;
    if (auto v = value("sim.ego"); !v.empty()) ego = v;
    if (auto v = value("generator"); !v.empty()) generator = v;
  }
  std::string out = generator.empty() ? sumocfg : "generator " + generator;
  if (!ego.empty()) out += ", ego " + ego;
  return out;
}

// Moves `recording` aside and removes it, unless a run holds it (its shared lock) or it is gone.
bool evict(const CachedRecording& r) {
  const int fd = ::open((r.folder / "manifest.json").c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  bool removed = false;
  if (::flock(fd, LOCK_EX | LOCK_NB) == 0) {
    const fs::path aside = r.folder.parent_path() /
                           (".evicted-" + host_name() + "-" + std::to_string(::getpid()) + "-" + std::to_string(aside_counter++));
    removed = ::rename(r.folder.c_str(), aside.c_str()) == 0;
    ::flock(fd, LOCK_UN);
    if (removed) {
      std::error_code ignored;
      fs::remove_all(aside, ignored);
      fs::remove(r.folder.parent_path(), ignored);  // the key's folder, when it held nothing else
    }
  }
  ::close(fd);
  return removed;
}

// A staging or aside folder of this host whose process is gone: "<prefix><host>-<pid>-<n>".
bool of_dead_run(const std::string& name) {
  for (const char* prefix : {".staging-", ".broken-", ".evicted-"}) {
    const std::string p = std::string(prefix) + host_name() + "-";
    if (name.rfind(p, 0) != 0) continue;
    const long pid = std::strtol(name.c_str() + p.size(), nullptr, 10);
    return pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
  }
  return false;
}

}  // namespace

std::optional<std::uint64_t> parse_size(const std::string& text) {
  if (text.empty()) return std::nullopt;
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || !std::isfinite(value) || value < 0) return std::nullopt;
  const std::string unit(end);
  double scale = 1;
  if (unit == "" || unit == "B") scale = 1;
  else if (unit == "k" || unit == "K" || unit == "kB") scale = 1e3;
  else if (unit == "M" || unit == "MB") scale = 1e6;
  else if (unit == "G" || unit == "GB") scale = 1e9;
  else if (unit == "T" || unit == "TB") scale = 1e12;
  else return std::nullopt;
  const double bytes = value * scale;
  if (bytes > 1.8e19) return std::nullopt;
  return static_cast<std::uint64_t>(std::llround(bytes));
}

std::string size_text(std::uint64_t bytes) {
  static const char* const names[] = {"B", "kB", "MB", "GB", "TB", "PB", "EB"};
  double v = static_cast<double>(bytes);
  int i = 0;
  while (v >= 1000 && i < 6) v /= 1000, ++i;
  char text[64];
  std::snprintf(text, sizeof text, i == 0 ? "%.0f %s" : "%.3g %s", v, names[i]);
  return text;
}

std::uint64_t cache_max_bytes() {
  const char* env = std::getenv("PGT_CACHE_MAX_SIZE");
  if (!env || !*env) return kDefaultCacheMaxBytes;
  const auto bytes = parse_size(env);
  if (!bytes)
    throw std::runtime_error(std::string("PGT_CACHE_MAX_SIZE: '") + env + "' is not a size (e.g. 500M, 10G, 0 for no cap)");
  return *bytes;
}

CacheContents cache_contents(const fs::path& cache) {
  CacheContents out;
  std::error_code ec;
  for (fs::directory_iterator keys(cache, ec), end; !ec && keys != end; keys.increment(ec)) {
    std::error_code kind;
    if (!keys->is_directory(kind)) {
      if (keys->is_regular_file(kind)) out.other_bytes += keys->file_size(kind);
      continue;
    }
    const std::string key = keys->path().filename().string();
    std::error_code inner;
    for (fs::directory_iterator it(keys->path(), inner), stop; !inner && it != stop; it.increment(inner)) {
      const std::string name = it->path().filename().string();
      const int frames = name.size() > 1 && name[0] == 'n' ? manifest_frames(it->path(), key).value_or(-1) : -1;
      const std::uint64_t bytes = it->is_directory(kind) ? folder_bytes(it->path()) : it->file_size(kind);
      if (frames < 0 || "n" + std::to_string(frames) != name) {
        out.other_bytes += bytes;
        continue;
      }
      CachedRecording r;
      r.folder = it->path();
      r.key = key;
      r.frames = frames;
      r.bytes = bytes;
      r.last_used = fs::last_write_time(it->path() / "manifest.json", kind);
      r.scenario = scenario_of(it->path());
      out.recording_bytes += bytes;
      out.recordings.push_back(std::move(r));
    }
  }
  std::sort(out.recordings.begin(), out.recordings.end(),
            [](const CachedRecording& a, const CachedRecording& b) { return a.last_used < b.last_used; });
  return out;
}

namespace {

// Removes the staging and aside folders of this host's dead runs (a run killed while it recorded or
// evicted): they count towards the cap, and no live run will remove them.
void remove_dead_runs_leftovers(const fs::path& cache) {
  std::error_code ec;
  for (fs::directory_iterator keys(cache, ec), end; !ec && keys != end; keys.increment(ec)) {
    std::error_code inner, kind;
    if (!keys->is_directory(kind)) continue;
    std::vector<fs::path> dead;
    for (fs::directory_iterator it(keys->path(), inner), stop; !inner && it != stop; it.increment(inner))
      if (of_dead_run(it->path().filename().string())) dead.push_back(it->path());
    std::error_code ignored;
    for (const fs::path& d : dead) fs::remove_all(d, ignored);
    if (!dead.empty()) fs::remove(keys->path(), ignored);  // only when empty
  }
}

}  // namespace

std::vector<CachedRecording> trim_cache(const fs::path& cache, std::uint64_t max_bytes, const fs::path& keep) {
  std::vector<CachedRecording> removed;
  if (max_bytes == 0) return removed;
  remove_dead_runs_leftovers(cache);
  const CacheContents contents = cache_contents(cache);
  std::uint64_t total = contents.total();
  std::error_code ec;
  // The recording kept goes first when it alone is beyond the cap: no trim could make room for it,
  // and the others need not make way for it.
  const CachedRecording* kept = nullptr;
  for (const CachedRecording& r : contents.recordings)
    if (!keep.empty() && fs::equivalent(r.folder, keep, ec)) kept = &r;
  if (kept && kept->bytes > max_bytes && evict(*kept)) {
    total -= std::min(total, kept->bytes);
    removed.push_back(*kept);
  }
  for (const CachedRecording& r : contents.recordings) {
    if (total <= max_bytes) break;
    if (&r == kept) continue;
    if (!evict(r)) continue;
    total -= std::min(total, r.bytes);
    removed.push_back(r);
  }
  return removed;
}

std::uint64_t clear_cache(const fs::path& cache) {
  std::uint64_t freed = 0;
  for (const CachedRecording& r : cache_contents(cache).recordings)
    if (evict(r)) freed += r.bytes;
  std::error_code ec;
  for (fs::directory_iterator keys(cache, ec), end; !ec && keys != end; keys.increment(ec)) {
    std::error_code inner;
    std::vector<fs::path> dead;
    for (fs::directory_iterator it(keys->path(), inner), stop; !inner && it != stop; it.increment(inner))
      if (of_dead_run(it->path().filename().string())) dead.push_back(it->path());
    for (const fs::path& d : dead) {
      freed += folder_bytes(d);
      std::error_code ignored;
      fs::remove_all(d, ignored);
    }
    std::error_code ignored;
    fs::remove(keys->path(), ignored);  // only when empty
  }
  return freed;
}

std::unique_ptr<RecordingLock> RecordingLock::acquire(const fs::path& recording) {
  const fs::path manifest = recording / "manifest.json";
  const int fd = ::open(manifest.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return nullptr;
  // Eviction holds the exclusive lock only while it renames the folder aside: a short wait.
  if (::flock(fd, LOCK_SH) != 0) {
    ::close(fd);
    return nullptr;
  }
  // Still there under its name (not moved aside while we waited for the lock)?
  struct stat held {}, named {};
  if (::fstat(fd, &held) != 0 || ::stat(manifest.c_str(), &named) != 0 || held.st_ino != named.st_ino ||
      held.st_dev != named.st_dev) {
    ::close(fd);
    return nullptr;
  }
  ::futimens(fd, nullptr);  // used now: the least recently used go first (fails quietly read-only)
  return std::unique_ptr<RecordingLock>(new RecordingLock(fd));
}

RecordingLock::~RecordingLock() { ::close(fd_); }

}  // namespace pgt::eval
