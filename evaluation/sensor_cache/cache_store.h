#pragma once
// The sensor cache's size (sensor_cache.h holds the recordings): a cap with least-recently-used
// eviction, as ccache's max_size. A recording's last use is its manifest's modification time (set
// when it is written and each time a run replays it). After each new recording the cache is trimmed
// to its cap, oldest use first, never one a run is replaying and the recording just written only
// when it alone is beyond the cap:
// a replaying run holds a shared lock (flock) on the recording's manifest, eviction takes the
// exclusive lock without waiting, renames the folder aside while holding it, then removes it. So a
// reader either keeps its recording whole or finds it gone before it starts (and records afresh).
//
// The cap: PGT_CACHE_MAX_SIZE ("500M", "10G", "2000000000"; 0: no cap), default 5 GB.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace pgt::eval {

inline constexpr std::uint64_t kDefaultCacheMaxBytes = 5'000'000'000ULL;

// "500M", "10G", "1.5G", "123" (bytes), "0": bytes (decimal units: k, M, G, T), nullopt when not a size.
std::optional<std::uint64_t> parse_size(const std::string& text);
std::string size_text(std::uint64_t bytes);  // "1.2 GB", "840 MB", "12 kB", "512 B"

// PGT_CACHE_MAX_SIZE, else kDefaultCacheMaxBytes; 0: no cap. Throws std::runtime_error naming the
// variable when it is not a size.
std::uint64_t cache_max_bytes();

// One complete recording (its manifest reads whole).
struct CachedRecording {
  std::filesystem::path folder;           // <cache>/<key>/n<frames>
  std::string key;
  int frames = 0;
  std::uint64_t bytes = 0;                // every file in it
  std::filesystem::file_time_type last_used;
  std::string scenario;                   // from key.txt, "" if none
};

struct CacheContents {
  std::vector<CachedRecording> recordings;  // oldest use first
  std::uint64_t recording_bytes = 0;
  std::uint64_t other_bytes = 0;            // staging folders of running or dead runs, leftovers
  std::uint64_t total() const { return recording_bytes + other_bytes; }
};

// What a cache folder holds (an absent folder holds nothing).
CacheContents cache_contents(const std::filesystem::path& cache);

// Removes recordings, least recently used first, until the cache holds at most max_bytes (0: no cap),
// skipping `keep` and recordings in use; `keep` itself goes when it alone holds more than max_bytes
// (it could never fit). First removes this host's dead runs' staging and aside folders. Returns the
// removed recordings.
std::vector<CachedRecording> trim_cache(const std::filesystem::path& cache, std::uint64_t max_bytes,
                                        const std::filesystem::path& keep = {});

// Removes every recording not in use, and staging folders of this host's dead runs; returns the
// bytes freed.
std::uint64_t clear_cache(const std::filesystem::path& cache);

// A replaying run's hold on its recording (the shared lock above); marks it used now.
class RecordingLock {
 public:
  // nullptr when the recording is gone (evicted since it was found) or cannot be locked.
  static std::unique_ptr<RecordingLock> acquire(const std::filesystem::path& recording);
  ~RecordingLock();
  RecordingLock(const RecordingLock&) = delete;
  RecordingLock& operator=(const RecordingLock&) = delete;

 private:
  explicit RecordingLock(int fd) : fd_(fd) {}
  int fd_;
};

}  // namespace pgt::eval
