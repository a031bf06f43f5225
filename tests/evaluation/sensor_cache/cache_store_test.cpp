// The sensor cache's cap (cache_store.h) on synthetic recordings: least recently used first, never
// the one kept or one a run is replaying; clear; sizes; the lock of a replaying run.
#include "evaluation/sensor_cache/cache_store.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <fstream>
#include <string>

#include "tests/evaluation/test_files.h"

namespace pgt::eval {
namespace {

namespace fs = std::filesystem;

// A complete recording of `frames` frames holding `bytes` bytes of frames, last used `age` ago.
fs::path add_recording(const fs::path& cache, const std::string& key, int frames, std::size_t bytes,
                       std::chrono::minutes age) {
  const fs::path folder = cache / key / ("n" + std::to_string(frames));
  fs::create_directories(folder);
  std::ofstream(folder / "frame_000000.bin", std::ios::binary) << std::string(bytes, 'x');
  std::ofstream(folder / "key.txt") << "sim.sumocfg follow_leader.sumocfg\nsim.ego ego\n";
  std::ofstream(folder / "manifest.json") << "{\"format\": 2, \"key\": \"" << key << "\", \"frames\": " << frames << "}\n";
  fs::last_write_time(folder / "manifest.json", fs::file_time_type::clock::now() - age);
  return folder;
}

TEST(CacheStore, SizesParseAndPrint) {
  EXPECT_EQ(parse_size("500M"), 500'000'000u);
  EXPECT_EQ(parse_size("1.5G"), 1'500'000'000u);
  EXPECT_EQ(parse_size("123"), 123u);
  EXPECT_EQ(parse_size("0"), 0u);
  EXPECT_EQ(parse_size("2kB"), 2000u);
  EXPECT_FALSE(parse_size("lots"));
  EXPECT_FALSE(parse_size("-1G"));
  EXPECT_FALSE(parse_size("5X"));
  EXPECT_FALSE(parse_size("1e30"));
  EXPECT_EQ(size_text(512), "512 B");
  EXPECT_EQ(size_text(848'000'000), "848 MB");
}

TEST(CacheStore, ListsRecordingsOldestUseFirstAndCountsTheRest) {
  const fs::path cache = testing::scratch_dir("cache_store", "list");
  add_recording(cache, "aaaa", 10, 1000, std::chrono::minutes(5));
  add_recording(cache, "bbbb", 20, 2000, std::chrono::minutes(50));
  fs::create_directories(cache / "aaaa" / ".staging-otherhost-1-0");
  std::ofstream(cache / "aaaa" / ".staging-otherhost-1-0" / "frame_000000.bin") << std::string(300, 'y');
  fs::create_directories(cache / "cccc" / "n5");  // no manifest: not a recording
  const CacheContents c = cache_contents(cache);
  ASSERT_EQ(c.recordings.size(), 2u);
  EXPECT_EQ(c.recordings[0].key, "bbbb");
  EXPECT_EQ(c.recordings[0].frames, 20);
  EXPECT_EQ(c.recordings[0].scenario, "follow_leader.sumocfg, ego ego");
  EXPECT_GT(c.recordings[0].bytes, 2000u);
  EXPECT_EQ(c.other_bytes, 300u);
  EXPECT_EQ(c.total(), c.recordings[0].bytes + c.recordings[1].bytes + 300u);
  EXPECT_TRUE(cache_contents(cache / "nowhere").recordings.empty());
}

TEST(CacheStore, TrimEvictsLeastRecentlyUsedFirstButNeverTheOneKeptOrInUse) {
  const fs::path cache = testing::scratch_dir("cache_store", "trim");
  const fs::path oldest = add_recording(cache, "k1", 10, 10'000, std::chrono::minutes(300));
  const fs::path old = add_recording(cache, "k2", 10, 10'000, std::chrono::minutes(200));
  const fs::path in_use = add_recording(cache, "k3", 10, 10'000, std::chrono::minutes(150));
  const fs::path recent = add_recording(cache, "k4", 10, 10'000, std::chrono::minutes(100));
  const fs::path kept = add_recording(cache, "k5", 10, 10'000, std::chrono::minutes(400));  // the one just written
  auto lock = RecordingLock::acquire(in_use);
  ASSERT_TRUE(lock);
  // The lock marks it used now: it is the most recent.
  EXPECT_EQ(cache_contents(cache).recordings.back().key, "k3");
  // Room for two recordings: k5 kept, k3 in use; k1, k2 then k4 go, oldest use first.
  const auto removed = trim_cache(cache, 25'000, kept);
  ASSERT_EQ(removed.size(), 3u);
  EXPECT_EQ(removed[0].key, "k1");
  EXPECT_EQ(removed[1].key, "k2");
  EXPECT_EQ(removed[2].key, "k4");
  EXPECT_FALSE(fs::exists(oldest));
  EXPECT_FALSE(fs::exists(cache / "k1"));  // the key's folder with it
  EXPECT_FALSE(fs::exists(recent));
  EXPECT_TRUE(fs::exists(kept / "frame_000000.bin"));
  EXPECT_TRUE(fs::exists(in_use / "frame_000000.bin"));
  // Under its cap, or no cap: nothing goes.
  EXPECT_TRUE(trim_cache(cache, 1'000'000).empty());
  EXPECT_TRUE(trim_cache(cache, 0).empty());
  lock.reset();
  ASSERT_EQ(trim_cache(cache, 15'000).size(), 1u);  // k5 (the oldest use) now that nothing is kept
  EXPECT_FALSE(fs::exists(kept));
  EXPECT_TRUE(fs::exists(in_use));
}

// The cap holds at rest: the recording kept goes when it alone is beyond the cap, and a dead run's
// staging folder (a run killed while it recorded) is removed rather than counted for ever.
TEST(CacheStore, TrimDropsAKeptRecordingBeyondTheCapAndDeadRunsLeftovers) {
  const fs::path cache = testing::scratch_dir("cache_store", "beyond");
  const fs::path small = add_recording(cache, "k1", 10, 1'000, std::chrono::minutes(100));
  const fs::path big = add_recording(cache, "k2", 10, 50'000, std::chrono::minutes(1));
  char name[256] = {};
  ::gethostname(name, sizeof name - 1);
  std::string host = name;  // as the cache writes it
  for (char& c : host)
    if (c == '-' || c == '/' || c == '.') c = '_';
  // pid 2^22 + 1 is beyond Linux's pid_max: no such process.
  const fs::path dead = cache / "k3" / (".staging-" + host + "-4194305-0");
  fs::create_directories(dead);
  std::ofstream(dead / "frame_000000.bin", std::ios::binary) << std::string(30'000, 'x');
  const auto removed = trim_cache(cache, 20'000, big);
  ASSERT_EQ(removed.size(), 1u);
  EXPECT_EQ(removed[0].key, "k2");
  EXPECT_FALSE(fs::exists(big));
  EXPECT_FALSE(fs::exists(dead));
  EXPECT_TRUE(fs::exists(small));  // the leftover's bytes did not push it out
  EXPECT_LE(cache_contents(cache).total(), 20'000u);
}

TEST(CacheStore, ClearRemovesEveryRecordingButOneInUseAndALockOnAnEvictedOneFails) {
  const fs::path cache = testing::scratch_dir("cache_store", "clear");
  const fs::path a = add_recording(cache, "a1", 3, 100, std::chrono::minutes(1));
  const fs::path b = add_recording(cache, "b1", 3, 100, std::chrono::minutes(2));
  {
    auto lock = RecordingLock::acquire(b);
    ASSERT_TRUE(lock);
    EXPECT_GT(clear_cache(cache), 100u);
    EXPECT_FALSE(fs::exists(a));
    EXPECT_TRUE(fs::exists(b));
  }
  clear_cache(cache);
  EXPECT_FALSE(fs::exists(b));
  EXPECT_FALSE(RecordingLock::acquire(b));  // found before, evicted since: the run records afresh
  EXPECT_TRUE(cache_contents(cache).recordings.empty());
}

}  // namespace
}  // namespace pgt::eval
