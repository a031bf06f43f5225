// pgt cache: what the sensor cache holds, and cleaning it (evaluation/sensor_cache/cache_store.h).
#include <chrono>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "evaluation/cli/arguments.h"
#include "evaluation/cli/commands.h"
#include "evaluation/sensor_cache/cache_store.h"

namespace pgt::eval {
namespace fs = std::filesystem;

const char* const kCacheUsage =
    "usage: pgt cache [size | list | trim [--max-size SIZE] | clear] [--cache DIR]\n"
    "The sensor cache (recordings of the stages before the tracker, README 'Sensor replay'):\n"
    "  size   (the default) its size, recordings and cap\n"
    "  list   one line per recording, least recently used first: key, frames, size, last use, scenario\n"
    "  trim   remove the least recently used recordings until it holds at most SIZE (default: the cap)\n"
    "  clear  remove every recording (those a run is replaying stay) and dead runs' staging folders\n"
    "DIR: --cache, else $PGT_CACHE_DIR, else out/.pgt-cache (pgt run's default beside out/<name>).\n"
    "The cap: $PGT_CACHE_MAX_SIZE (500M, 10G; 0: none), default 5 GB; each run that records trims\n"
    "the cache to it, least recently used first.\n";

namespace {

std::string when(fs::file_time_type t) {
  const auto system = std::chrono::time_point_cast<std::chrono::system_clock::duration>(
      t - fs::file_time_type::clock::now() + std::chrono::system_clock::now());
  const std::time_t seconds = std::chrono::system_clock::to_time_t(system);
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  std::ostringstream out;
  out << std::put_time(&utc, "%Y-%m-%d %H:%M UTC");
  return out.str();
}

std::uint64_t size_flag(const std::string& flag, const std::string& text) {
  const auto bytes = parse_size(text);
  if (!bytes) throw UsageError(flag + ": '" + text + "' is not a size (e.g. 500M, 10G)");
  return *bytes;
}

}  // namespace

int cache_command(const std::vector<std::string>& args) {
  std::string action;
  std::optional<fs::path> dir;
  std::optional<std::uint64_t> max_size;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= args.size()) throw UsageError(a + " needs a value");
      return args[++i];
    };
    if (a == "--help" || a == "-h") {
      std::cout << kCacheUsage;
      return 0;
    } else if (a == "--cache") {
      dir = fs::path(value());
    } else if (a == "--max-size") {
      max_size = size_flag(a, value());
    } else if (!a.empty() && a[0] == '-') {
      throw UsageError("unknown option '" + a + "'");
    } else if (action.empty()) {
      if (a != "size" && a != "list" && a != "trim" && a != "clear") throw UsageError("unknown action '" + a + "' (size, list, trim, clear)");
      action = a;
    } else {
      throw UsageError("unexpected argument '" + a + "'");
    }
  }
  if (action.empty()) action = "size";
  if (max_size && action != "trim") throw UsageError("--max-size goes with trim");
  if (!dir) {
    const char* env = std::getenv("PGT_CACHE_DIR");
    dir = env && *env ? fs::path(env) : fs::path("out") / ".pgt-cache";
  }
  std::error_code ec;
  if (fs::exists(*dir, ec) && !fs::is_directory(*dir, ec)) throw std::runtime_error(dir->string() + ": not a folder");
  const std::uint64_t cap = cache_max_bytes();
  const std::string cap_text = cap ? size_text(cap) : std::string("none");

  if (action == "size") {
    const CacheContents c = cache_contents(*dir);
    std::cout << dir->string() << ": " << size_text(c.total()) << " in " << c.recordings.size() << " recording"
              << (c.recordings.size() == 1 ? "" : "s");
    if (c.other_bytes) std::cout << " (" << size_text(c.other_bytes) << " of it staging and leftovers)";
    std::cout << "; cap " << cap_text << " (PGT_CACHE_MAX_SIZE)\n";
  } else if (action == "list") {
    const CacheContents c = cache_contents(*dir);
    for (const CachedRecording& r : c.recordings)
      std::cout << r.key.substr(0, 12) << "  " << std::setw(6) << r.frames << " frames  " << std::setw(9) << size_text(r.bytes)
                << "  " << when(r.last_used) << "  " << r.scenario << "\n";
    std::cout << c.recordings.size() << " recording" << (c.recordings.size() == 1 ? "" : "s") << ", " << size_text(c.total())
              << "; cap " << cap_text << "\n";
  } else if (action == "trim") {
    const std::uint64_t to = max_size.value_or(cap);
    std::uint64_t freed = 0;
    const auto removed = trim_cache(*dir, to, {});
    for (const auto& r : removed) freed += r.bytes;
    std::cout << dir->string() << ": removed " << removed.size() << " recording" << (removed.size() == 1 ? "" : "s") << " ("
              << size_text(freed) << "); " << size_text(cache_contents(*dir).total()) << " left"
              << (to ? ", at most " + size_text(to) : std::string()) << "\n";
  } else {
    const std::uint64_t freed = clear_cache(*dir);
    std::cout << dir->string() << ": freed " << size_text(freed) << "; " << size_text(cache_contents(*dir).total()) << " left\n";
  }
  return 0;
}

}  // namespace pgt::eval
