// Sensor replay end to end through `pgt run` (run_command, in-process): a replayed run's outputs
// equal a fresh run's, an incomplete recording is never used, --no-cache writes no cache.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "evaluation/cli/commands.h"
#include "evaluation/sensor_cache/cache_store.h"
#include "tests/evaluation/test_files.h"

namespace pgt::eval {
namespace {

namespace fs = std::filesystem;

// A user's own cache settings must not steer these tests (nor receive their recordings): each test
// sets what it tests. Cleared once, before any test of this binary runs.
[[maybe_unused]] const bool kCacheEnvironmentCleared = [] {
  ::unsetenv("PGT_CACHE_DIR");
  ::unsetenv("PGT_CACHE_MAX_SIZE");
  return true;
}();
const fs::path kScenarios = fs::path(PGT_SOURCE_DIR) / "scenarios";

std::string read(const fs::path& p) { return testing::read_text(p); }

std::string without_timings(const std::string& json) {
  return std::regex_replace(json, std::regex("\"timing_ms\": \\{[^}]*\\}"), "\"timing_ms\": {}");
}

// follow_leader, 20 frames, with two panels and no video (the video is not compared).
fs::path short_scenario(const fs::path& root) {
  const fs::path dir = root / "scenario";
  fs::create_directories(dir);
  for (const auto& entry : fs::directory_iterator(kScenarios / "follow_leader"))
    if (entry.path().extension() == ".xml" || entry.path().extension() == ".sumocfg")
      fs::copy_file(entry.path(), dir / entry.path().filename());
  std::string yaml = read(kScenarios / "follow_leader" / "scenario.yaml");
  yaml = std::regex_replace(yaml, std::regex("\nframes: [0-9]+"), "\nframes: 20");
  yaml = std::regex_replace(yaml, std::regex("\npanel_frames: [^\n]*"), "\npanel_frames: [4, 17]");
  std::ofstream(dir / "scenario.yaml") << yaml;
  return dir;
}

// One `pgt run`; returns its exit code and what it printed on stderr.
std::pair<int, std::string> run(std::vector<std::string> args) {
  ::testing::internal::CaptureStderr();
  args.insert(args.begin(), "run");
  const int code = pgt_main(args);
  return {code, ::testing::internal::GetCapturedStderr()};
}

std::vector<fs::path> recordings(const fs::path& cache) {
  std::vector<fs::path> found;
  if (!fs::exists(cache)) return found;
  for (const auto& key : fs::directory_iterator(cache))
    for (const auto& entry : fs::directory_iterator(key.path())) found.push_back(entry.path());
  return found;
}

void expect_same_outputs(const fs::path& a, const fs::path& b) {
  EXPECT_EQ(without_timings(read(a / "metrics.json")), without_timings(read(b / "metrics.json")));
  EXPECT_EQ(read(a / "frames.csv"), read(b / "frames.csv"));
  for (const char* panel : {"panel_4.png", "panel_17.png"}) {
    ASSERT_TRUE(fs::exists(a / panel)) << panel;
    EXPECT_EQ(read(a / panel), read(b / panel)) << panel;
  }
}

TEST(SensorReplay, ReplayedRunEqualsFreshRun) {
  const fs::path root = testing::scratch_dir("sensor_replay", "identity");
  const std::string scenario = short_scenario(root).string();
  const std::string cache = (root / "cache").string();
  const std::vector<std::string> common = {scenario, "--set", "evaluation.video_every=0"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = common;
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
  };

  const auto fresh = run(with({"--no-cache", "--out", (root / "fresh").string()}));
  ASSERT_NE(fresh.first, 2) << fresh.second;
  const auto recorded = run(with({"--cache", cache, "--out", (root / "recorded").string()}));
  EXPECT_NE(recorded.second.find("sensor cache: recording"), std::string::npos) << recorded.second;
  const auto replayed = run(with({"--cache", cache, "--out", (root / "replayed").string()}));
  EXPECT_NE(replayed.second.find("sensor cache: replaying"), std::string::npos) << replayed.second;
  EXPECT_EQ(fresh.first, recorded.first);
  EXPECT_EQ(fresh.first, replayed.first);
  expect_same_outputs(root / "fresh", root / "recorded");
  expect_same_outputs(root / "fresh", root / "replayed");
  ASSERT_EQ(recordings(cache).size(), 1u);
  EXPECT_EQ(recordings(cache)[0].filename(), "n20");

  // A tracker-only change and a shorter run replay the same recording.
  const auto tracker_only = run(with({"--cache", cache, "--set", "tracker.particles_per_cell=20", "--set",
                                      "tracker.seed=5", "--no-report", "--out", (root / "tracker_only").string()}));
  EXPECT_NE(tracker_only.second.find("sensor cache: replaying"), std::string::npos) << tracker_only.second;
  const auto shorter = run(with({"--cache", cache, "--frames", "8", "--no-report", "--out", (root / "shorter").string()}));
  EXPECT_NE(shorter.second.find("sensor cache: replaying"), std::string::npos) << shorter.second;
  // A world change records anew.
  const auto other_world = run(with({"--cache", cache, "--frames", "8", "--set", "camera.pitch_deg=1", "--no-report",
                                     "--out", (root / "other_world").string()}));
  EXPECT_NE(other_world.second.find("sensor cache: recording"), std::string::npos) << other_world.second;
  EXPECT_EQ(recordings(cache).size(), 2u);
}

// The scenery's keys (static truth, sim::Frame::scenery_keys) are part of the recording: a replayed
// run on the scenery test configuration (tests/data/scenery: the ego drives toward a building)
// measures what the fresh run measures.
TEST(SensorReplay, SceneryTruthIsReplayed) {
  const fs::path root = testing::scratch_dir("sensor_replay", "scenery");
  const std::string config = (fs::path(PGT_BINARY_DIR) / "test_data" / "scenery" / "scenery.sumocfg").string();
  const std::string cache = (root / "cache").string();
  const std::vector<std::string> common = {"--sumocfg", config, "--ego", "ego", "--frames", "110", "--no-report"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = common;
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
  };
  const auto fresh = run(with({"--no-cache", "--out", (root / "fresh").string()}));
  ASSERT_NE(fresh.first, 2) << fresh.second;
  run(with({"--cache", cache, "--out", (root / "recorded").string()}));
  const auto replayed = run(with({"--cache", cache, "--out", (root / "replayed").string()}));
  EXPECT_NE(replayed.second.find("sensor cache: replaying"), std::string::npos) << replayed.second;
  EXPECT_EQ(without_timings(read(root / "fresh" / "metrics.json")), without_timings(read(root / "replayed" / "metrics.json")));
}

TEST(SensorReplay, ReplayedRunWithCameraFaultsEqualsFreshRun) {
  // Image noise, a right-camera rotation and the body's pitch (the ego accelerates from t = 1 s,
  // frame 20): the recording keeps the faulty images' results and the pitch the truth needs.
  const fs::path root = testing::scratch_dir("sensor_replay", "faults");
  const std::string scenario = short_scenario(root).string();
  const std::string cache = (root / "cache").string();
  const std::vector<std::string> common = {scenario, "--frames", "30", "--set", "evaluation.video_every=0",
                                           "--set", "camera.read_noise_grey=3", "--set", "camera.right_pitch_error_deg=0.1",
                                           "--set", "camera.body_pitch_gain_deg_per_mps2=0.5"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = common;
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
  };
  const auto fresh = run(with({"--no-cache", "--out", (root / "fresh").string()}));
  ASSERT_NE(fresh.first, 2) << fresh.second;
  const auto recorded = run(with({"--cache", cache, "--out", (root / "recorded").string()}));
  EXPECT_NE(recorded.second.find("sensor cache: recording"), std::string::npos) << recorded.second;
  const auto replayed = run(with({"--cache", cache, "--out", (root / "replayed").string()}));
  EXPECT_NE(replayed.second.find("sensor cache: replaying"), std::string::npos) << replayed.second;
  expect_same_outputs(root / "fresh", root / "recorded");
  expect_same_outputs(root / "fresh", root / "replayed");
  // And the faults did reach the sensors: the clean run's metrics differ.
  const auto clean = run({scenario, "--frames", "30", "--set", "evaluation.video_every=0", "--no-cache", "--no-report",
                          "--out", (root / "clean").string()});
  ASSERT_NE(clean.first, 2) << clean.second;
  EXPECT_NE(without_timings(read(root / "clean" / "metrics.json")), without_timings(read(root / "fresh" / "metrics.json")));
}

TEST(SensorReplay, IncompleteRecordingIsNotUsedAndIsRebuilt) {
  const fs::path root = testing::scratch_dir("sensor_replay", "incomplete");
  const std::string scenario = short_scenario(root).string();
  const std::string cache = (root / "cache").string();
  const std::vector<std::string> args = {scenario, "--frames", "6", "--no-report", "--cache", cache, "--out"};
  auto run_into = [&](const std::string& out) {
    std::vector<std::string> a = args;
    a.push_back((root / out).string());
    return run(a);
  };
  ASSERT_NE(run_into("first").first, 2);
  ASSERT_EQ(recordings(cache).size(), 1u);
  const fs::path recording = recordings(cache)[0];

  // A recording without its manifest (written last) is as good as none.
  fs::remove(recording / "manifest.json");
  // Staging folders of runs that died: the next recording removes this host's (no such process),
  // never another host's (its run may be alive).
  char name[256] = {};
  ::gethostname(name, sizeof name - 1);
  std::string host = name;
  for (char& c : host)
    if (c == '-' || c == '/' || c == '.') c = '_';
  const fs::path own_dead = recording.parent_path() / (".staging-" + host + "-999999999-0");
  const fs::path other_host = recording.parent_path() / ".staging-otherhost-999999999-0";
  fs::create_directories(own_dead);
  fs::create_directories(other_host);
  const auto second = run_into("second");
  EXPECT_NE(second.second.find("sensor cache: recording"), std::string::npos) << second.second;
  EXPECT_TRUE(fs::exists(recording / "manifest.json"));  // rebuilt in its place
  EXPECT_EQ(read(root / "first" / "frames.csv"), read(root / "second" / "frames.csv"));
  EXPECT_FALSE(fs::exists(own_dead));
  EXPECT_TRUE(fs::exists(other_host));
  int staging = 0;
  for (const auto& entry : fs::directory_iterator(recording.parent_path()))
    staging += entry.path().filename().string().rfind(".staging-", 0) == 0;
  EXPECT_EQ(staging, 1);  // the other host's alone

  // A corrupt frame fails the replay with a message naming the file, rather than replaying wrong data.
  {
    std::fstream f(recording / "frame_000003.bin", std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(100);
    f.put('\x5a');
  }
  const auto third = run_into("third");
  EXPECT_EQ(third.first, 2);
  EXPECT_NE(third.second.find("frame_000003.bin"), std::string::npos) << third.second;

  // Each frame carries its index: a whole, valid frame file in another's place is refused.
  fs::copy_file(recording / "frame_000002.bin", recording / "frame_000001.bin", fs::copy_options::overwrite_existing);
  const auto fourth = run_into("fourth");
  EXPECT_EQ(fourth.first, 2);
  EXPECT_NE(fourth.second.find("frame_000001.bin: holds frame 2, not frame 1"), std::string::npos) << fourth.second;
}

// The cache's cap (PGT_CACHE_MAX_SIZE): a run that records evicts the least recently used
// recordings, never its own; replaying one marks it used.
TEST(SensorReplay, TheCapEvictsTheLeastRecentlyUsedRecording) {
  const fs::path root = testing::scratch_dir("sensor_replay", "cap");
  const std::string scenario = short_scenario(root).string();
  const std::string cache = (root / "cache").string();
  auto run_with = [&](const std::string& out, const std::string& set) {
    return run({scenario, "--frames", "3", "--no-report", "--set", set, "--cache", cache, "--out", (root / out).string()});
  };
  ASSERT_NE(run_with("a", "stereo.num_disparities=48").first, 2);
  ASSERT_NE(run_with("b", "stereo.num_disparities=32").first, 2);
  ASSERT_EQ(recordings(cache).size(), 2u);
  ASSERT_NE(run_with("a2", "stereo.num_disparities=48").first, 2);  // a replayed: b is now the least recently used
  // Room for one recording and a half (they differ by a few per cent): a and b go for c.
  const std::string cap = std::to_string(cache_contents(cache).recordings.front().bytes * 3 / 2);
  ::setenv("PGT_CACHE_MAX_SIZE", cap.c_str(), 1);
  const auto c = run_with("c", "stereo.num_disparities=16");
  ::unsetenv("PGT_CACHE_MAX_SIZE");
  EXPECT_NE(c.second.find("sensor cache: evicted 2 least recently used recordings"), std::string::npos) << c.second;
  const auto left = recordings(cache);
  ASSERT_EQ(left.size(), 1u);
  EXPECT_NE(read(left[0] / "key.txt").find("stereo.num_disparities = 16"), std::string::npos);
  // A cap below one recording: the run's own goes too (it could never fit), and it says so.
  ::setenv("PGT_CACHE_MAX_SIZE", "1", 1);
  const auto d = run_with("d", "stereo.num_disparities=32");
  ::unsetenv("PGT_CACHE_MAX_SIZE");
  EXPECT_NE(d.second.find("sensor cache: evicted 1 least recently used recording"), std::string::npos) << d.second;
  EXPECT_NE(d.second.find("is larger than the cap of 1 B (PGT_CACHE_MAX_SIZE): not kept"), std::string::npos) << d.second;
  EXPECT_TRUE(recordings(cache).empty());
  EXPECT_LE(cache_contents(cache).total(), 1u);
}

// The other writers: a sweep's, suite's or tune's runs are `pgt run` children, each trimming after
// its recording. Two seeds at -j 2 under a cap below one recording leave the cache at most at its
// cap once the sweep is done (the children inherit PGT_CACHE_MAX_SIZE).
TEST(SensorReplay, ASweepsRunsKeepTheCacheUnderItsCap) {
  const fs::path root = testing::scratch_dir("sensor_replay", "sweep_cap");
  const std::string scenario = short_scenario(root).string();
  const fs::path cache = root / "cache";
  const fs::path log = root / "sweep.log";
  const std::string command = "PGT_CACHE_MAX_SIZE=10k '" + (fs::path(PGT_BINARY_DIR) / "pgt").string() + "' sweep '" + scenario +
                              "' --param tracker.seed=1,2 --seeds 1-2 --frames 3 -j 2 --cache '" + cache.string() +
                              "' --out '" + (root / "sweep").string() + "' >'" + log.string() + "' 2>&1";
  const int status = std::system(command.c_str());
  const std::string err = read(log);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) != 2) << err;
  EXPECT_TRUE(fs::exists(root / "sweep" / "points" / "3" / "metrics.json")) << err;
  EXPECT_LE(cache_contents(cache).total(), 10'000u);
}

TEST(SensorReplay, NoCacheWritesNoCache) {
  const fs::path root = testing::scratch_dir("sensor_replay", "no_cache");
  const std::string scenario = short_scenario(root).string();
  const fs::path env_cache = root / "env_cache";
  ::setenv("PGT_CACHE_DIR", env_cache.c_str(), 1);
  const auto result = run({scenario, "--frames", "4", "--no-report", "--no-cache", "--out", (root / "out").string()});
  ::unsetenv("PGT_CACHE_DIR");
  ASSERT_NE(result.first, 2) << result.second;
  EXPECT_EQ(result.second.find("sensor cache"), std::string::npos) << result.second;
  EXPECT_FALSE(fs::exists(env_cache));
  EXPECT_FALSE(fs::exists(root / ".pgt-cache"));  // the default place
  EXPECT_TRUE(fs::exists(root / "out" / "metrics.json"));
  // And the two flags exclude each other.
  EXPECT_EQ(run({scenario, "--no-cache", "--cache", env_cache.string(), "--out", (root / "out").string()}).first, 2);
}

TEST(SensorReplay, UnwritableCacheRunsWithoutRecording) {
  const fs::path root = testing::scratch_dir("sensor_replay", "unwritable");
  const std::string scenario = short_scenario(root).string();
  std::ofstream(root / "not_a_folder") << "x";
  const auto result = run({scenario, "--frames", "3", "--no-report", "--cache", (root / "not_a_folder").string(),
                           "--out", (root / "out").string()});
  EXPECT_NE(result.first, 2) << result.second;
  EXPECT_NE(result.second.find("sensor cache: not recording"), std::string::npos) << result.second;
  EXPECT_TRUE(fs::exists(root / "out" / "metrics.json"));
}

TEST(SensorReplay, DefaultCacheLiesBesideTheOutputOrInPgtCacheDir) {
  const fs::path root = testing::scratch_dir("sensor_replay", "default");
  const std::string scenario = short_scenario(root).string();
  ASSERT_NE(run({scenario, "--frames", "3", "--no-report", "--out", (root / "runs" / "a").string()}).first, 2);
  EXPECT_EQ(recordings(root / "runs" / ".pgt-cache").size(), 1u);
  ::setenv("PGT_CACHE_DIR", (root / "env_cache").c_str(), 1);
  const auto replayed = run({scenario, "--frames", "3", "--no-report", "--out", (root / "runs" / "b").string()});
  ::unsetenv("PGT_CACHE_DIR");
  EXPECT_NE(replayed.second.find("sensor cache: recording"), std::string::npos) << replayed.second;
  EXPECT_EQ(recordings(root / "env_cache").size(), 1u);
}

}  // namespace
}  // namespace pgt::eval
