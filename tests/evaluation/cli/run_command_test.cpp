// Runs `pgt run` in-process (run_command, the same code path as the executable).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include <signal.h>

#include <chrono>
#include <thread>

#include "evaluation/cli/commands.h"
#include "evaluation/io/process.h"
#include "tests/evaluation/test_files.h"

namespace pgt::eval {
namespace {

namespace fs = std::filesystem;
const fs::path kScenarios = fs::path(PGT_SOURCE_DIR) / "scenarios";

fs::path out_dir(const std::string& name) { return testing::scratch_dir("run", name); }
std::string read(const fs::path& p) { return testing::read_text(p); }

// metrics.json without the timing block, which is the one part allowed to differ.
std::string without_timings(const std::string& json) {
  return std::regex_replace(json, std::regex("\"timing_ms\": \\{[^}]*\\}"), "\"timing_ms\": {}");
}

// A copy of a scenario folder (with its built net) whose scenario.yaml is replaced.
fs::path scenario_copy(const std::string& name, const std::string& yaml) {
  const fs::path dir = out_dir("scenario_" + name);
  fs::create_directories(dir);
  for (const auto& entry : fs::directory_iterator(kScenarios / "follow_leader"))
    if (entry.path().extension() == ".xml" || entry.path().extension() == ".sumocfg")
      fs::copy_file(entry.path(), dir / entry.path().filename());
  std::ofstream(dir / "scenario.yaml") << yaml;
  return dir;
}

const char* kYaml =
    "name: copy\n"
    "sumo: { config: follow_leader.sumocfg, ego: ego, seed: 1 }\n"
    "frames: 12\n"
    "dt: 0.05\n";

TEST(RunCommand, SameSeedGivesIdenticalMetricsApartFromTimings) {
  const auto a = out_dir("repeat_a"), b = out_dir("repeat_b");
  const std::string scenario = (kScenarios / "follow_leader").string();
  // Both fresh (no sensor replay): the pipeline itself must repeat.
  const int first = pgt_main({"run", scenario, "--frames", "25", "--no-report", "--no-cache", "--out", a.string()});
  const int second = pgt_main({"run", scenario, "--frames", "25", "--no-report", "--no-cache", "--out", b.string()});
  ASSERT_NE(first, 2);
  ASSERT_EQ(first, second);
  const std::string metrics = read(a / "metrics.json");
  EXPECT_NE(metrics.find("\"objects\""), std::string::npos);
  EXPECT_NE(metrics.find("\"leader\""), std::string::npos);
  EXPECT_NE(metrics.find("\"speed_mae_kmh\""), std::string::npos);
  EXPECT_EQ(without_timings(metrics), without_timings(read(b / "metrics.json")));
  EXPECT_EQ(read(a / "frames.csv"), read(b / "frames.csv"));
  // No staging folder is left behind.
  for (const auto& entry : fs::directory_iterator(a)) EXPECT_EQ(entry.path().filename().string().rfind(".pgt", 0), std::string::npos);
}

TEST(RunCommand, BadInputExitsTwoAndWritesNothing) {
  const std::string scenario = (kScenarios / "follow_leader").string();
  const auto out = out_dir("bad");
  // An unknown metric in a check.
  const fs::path unknown_metric = scenario_copy(
      "metric", std::string(kYaml) + "checks:\n  - { metric: objects.leader.speed_mea_kmh, max: 1.0 }\n");
  EXPECT_EQ(pgt_main({"run", unknown_metric.string(), "--out", out.string()}), 2);
  // An unknown --set key, in each block.
  EXPECT_EQ(pgt_main({"run", scenario, "--set", "tracker.particles_per_cel=25", "--out", out.string()}), 2);
  EXPECT_EQ(pgt_main({"run", scenario, "--set", "reconstruction.nonsense=1", "--out", out.string()}), 2);
  EXPECT_EQ(pgt_main({"run", scenario, "--set", "stereo.nonsense=1", "--out", out.string()}), 2);
  EXPECT_EQ(pgt_main({"run", scenario, "--set", "evaluation.nonsense=1", "--out", out.string()}), 2);
  EXPECT_EQ(pgt_main({"run", scenario, "--set", "nonsense=1", "--out", out.string()}), 2);
  // An impossible parameter; sizes that would exhaust memory or fail inside GL, refused up front.
  EXPECT_EQ(pgt_main({"run", scenario, "--set", "tracker.particles_per_cell=0", "--out", out.string()}), 2);
  EXPECT_EQ(pgt_main({"run", scenario, "--set", "tracker.grid.rows=100000", "--set", "tracker.grid.cols=100000", "--out",
                      out.string()}),
            2);
  EXPECT_EQ(pgt_main({"run", scenario, "--set", "tracker.grid.rows=10000", "--set", "tracker.grid.cols=10000", "--out",
                      out.string()}),
            2);
  EXPECT_EQ(pgt_main({"run", scenario, "--set", "camera.width=16384", "--out", out.string()}), 2);
  EXPECT_FALSE(fs::exists(out)) << "nothing is created before the input is known good";
  // A scenario without frames.
  const fs::path no_frames = scenario_copy("frames", "name: copy\nsumo: { config: follow_leader.sumocfg, ego: ego }\nframes: 0\n");
  EXPECT_EQ(pgt_main({"run", no_frames.string(), "--out", out.string()}), 2);
  // An ego that does not exist.
  EXPECT_EQ(pgt_main({"run", "--sumocfg", (kScenarios / "follow_leader" / "follow_leader.sumocfg").string(), "--ego",
                         "nobody", "--frames", "5", "--out", out.string()}),
            2);
  EXPECT_FALSE(fs::exists(out / "metrics.json"));
  // A run that fails once SUMO loads leaves no folder it made behind.
  const fs::path fresh = out_dir("ego_fails");  // (out_dir empties it: called once)
  const fs::path nested = fresh / "a" / "b";
  EXPECT_EQ(pgt_main({"run", "--sumocfg", (kScenarios / "follow_leader" / "follow_leader.sumocfg").string(), "--ego",
                      "nobody", "--frames", "5", "--no-cache", "--out", nested.string()}),
            2);
  EXPECT_FALSE(fs::exists(fresh)) << "an empty folder left after a failed load";
  // An output folder that cannot be written.
  const fs::path file = out_dir("not_a_folder");
  fs::create_directories(file.parent_path());
  std::ofstream(file) << "x";
  EXPECT_EQ(pgt_main({"run", scenario, "--frames", "3", "--out", (file / "sub").string()}), 2);
}

TEST(RunCommand, ChecksDecideTheExitCode) {
  const auto out = out_dir("checks");
  const fs::path passing =
      scenario_copy("pass", std::string(kYaml) + "checks:\n  - { metric: particles.max, min: 1 }\n");
  EXPECT_EQ(pgt_main({"run", passing.string(), "--no-report", "--out", out.string()}), 0);
  const fs::path failing =
      scenario_copy("fail", std::string(kYaml) + "checks:\n  - { metric: particles.max, max: 1 }\n");
  EXPECT_EQ(pgt_main({"run", failing.string(), "--no-report", "--out", out.string()}), 1);
  EXPECT_NE(read(out / "metrics.json").find("\"pass\": false"), std::string::npos);
}

// What a dead run left (its staging folder) and what an earlier, longer run wrote (a plot of an
// object this run does not have) are gone after a run; metrics.json, written last, marks it whole.
TEST(RunCommand, LeavesNoStaleStagingOrOutputs) {
  const auto out = out_dir("stale");
  fs::create_directories(out / ".pgt-partial-999999999" / "video_frames");
  std::ofstream(out / "speed_ghost.png") << "old";
  std::ofstream(out / "notes.txt") << "the user's";
  const int code = pgt_main({"run", (kScenarios / "follow_leader").string(), "--frames", "12", "--no-cache", "--out", out.string()});
  ASSERT_NE(code, 2);
  EXPECT_FALSE(fs::exists(out / ".pgt-partial-999999999"));
  EXPECT_FALSE(fs::exists(out / "speed_ghost.png"));
  EXPECT_TRUE(fs::exists(out / "notes.txt")) << "files a run does not write stay";
  EXPECT_TRUE(fs::exists(out / "metrics.json"));
}


// SIGTERM and SIGINT on `pgt run` end it at the next frame with exit 2 and one line, and remove its
// staging folder (.pgt-partial-<pid>); the user's files in --out stay, nothing half-written appears.
TEST(RunCommand, SigtermAndSigintRemoveThePartialOutputs) {
  for (const int signal : {SIGTERM, SIGINT}) {
    SCOPED_TRACE("signal " + std::to_string(signal));
    const auto out = out_dir("signal_" + std::to_string(signal));
    fs::create_directories(out);
    std::ofstream(out / "notes.txt") << "the user's";
    const fs::path log = out.parent_path() / ("signal_" + std::to_string(signal) + ".log");
    const pid_t pid = spawn_process({{(fs::path(PGT_BINARY_DIR) / "pgt").string(), "run", (kScenarios / "follow_leader").string(),
                                      "--no-cache", "--out", out.string()},
                                     log, log});
    const fs::path staging = out / (".pgt-partial-" + std::to_string(pid));
    const auto start = std::chrono::steady_clock::now();
    while (!fs::exists(staging) && std::chrono::steady_clock::now() - start < std::chrono::seconds(60))
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    ASSERT_TRUE(fs::exists(staging)) << read(log);
    ::kill(pid, signal);
    const int code = wait_process(pid);
    const std::string text = read(log);
    EXPECT_EQ(code, 2) << text;
    EXPECT_NE(text.find("pgt run: error: interrupted by signal " + std::to_string(signal) +
                        "; the run's partial outputs were removed\n"),
              std::string::npos)
        << text;
    EXPECT_FALSE(fs::exists(staging));
    for (const auto& e : fs::directory_iterator(out)) EXPECT_EQ(e.path().filename(), "notes.txt");
  }
}

}  // namespace
}  // namespace pgt::eval
