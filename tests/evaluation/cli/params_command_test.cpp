// pgt params, --params FILE and 64-bit seeds through pgt_main (the executable's code path).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "evaluation/cli/commands.h"
#include "tracker/grid/tracker_config.h"
#include "tests/evaluation/test_files.h"

namespace pgt::eval {
namespace {

namespace fs = std::filesystem;
const fs::path kScenarios = fs::path(PGT_SOURCE_DIR) / "scenarios";

fs::path out_dir(const std::string& name) { return testing::scratch_dir("params", name); }

struct Result {
  int code;
  std::string out, err;
};

Result run(const std::vector<std::string>& args) {
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  const int code = pgt_main(args);
  std::string out = ::testing::internal::GetCapturedStdout();
  return {code, out, ::testing::internal::GetCapturedStderr()};
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

fs::path write(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  std::ofstream(file) << text;
  return file;
}

nlohmann::json metrics(const fs::path& dir) {
  std::ifstream in(dir / "metrics.json");
  return nlohmann::json::parse(in);
}

TEST(ParamsCommand, ListsEveryKeyWithTypeDefaultRangeUnitAndDoc) {
  const Result all = run({"params"});
  ASSERT_EQ(all.code, 0) << all.err;
  const auto rows = lines(all.out);
  ASSERT_GT(rows.size(), 100u);
  EXPECT_EQ(rows[0].rfind("KEY", 0), 0u);
  for (const char* column : {"TYPE", "DEFAULT", "RANGE", "UNIT", "DOC"}) EXPECT_NE(rows[0].find(column), std::string::npos);
  auto row = [&](const std::string& key) {
    for (const auto& r : rows)
      if (r.rfind(key + " ", 0) == 0) return r;
    return std::string();
  };
  const std::string nc = row("tracker.particles_per_cell");
  for (const char* piece : {" int ", " 50 ", " [1, 65535] ", " particles ", "N_C"}) EXPECT_NE(nc.find(piece), std::string::npos) << nc;
  const std::string seed = row("tracker.seed");
  EXPECT_NE(seed.find(" uint64 "), std::string::npos) << seed;
  for (const char* key : {"frames", "sumo.seed", "camera.focal_px", "odometry.speed_noise_mps", "stereo.sgbm_mode",
                          "reconstruction.use_motion", "evaluation.video_every", "param.heading_deg"})
    EXPECT_FALSE(row(key).empty()) << key;

  // The scenario families' keys: one row per family that has the key, its doc naming the family.
  const Result families = run({"params", "param."});
  ASSERT_EQ(families.code, 0) << families.err;
  const std::string heading = lines(families.out).at(1);
  for (const char* piece : {"param.heading_deg ", " real ", " 135 ", " [0, 360] ", " deg ", "straight_path: "})
    EXPECT_NE(heading.find(piece), std::string::npos) << heading;
  const std::string offset = row("param.offset_m");
  EXPECT_NE(offset.find(" real or auto "), std::string::npos) << offset;

  const Result tracker = run({"params", "tracker."});
  ASSERT_EQ(tracker.code, 0);
  const auto tracker_rows = lines(tracker.out);
  EXPECT_EQ(tracker_rows.size(), 1 + grid::tracker_parameters().parameters().size());  // the header and every tracker key
  for (std::size_t i = 1; i < tracker_rows.size(); ++i) EXPECT_EQ(tracker_rows[i].rfind("tracker.", 0), 0u) << tracker_rows[i];

  const Result none = run({"params", "trakcer."});
  EXPECT_EQ(none.code, 2);
  EXPECT_EQ(none.err, "pgt params: error: no key starts with 'trakcer.' (pgt params lists them all)\n");
  EXPECT_EQ(run({"params", "a", "b"}).code, 2);
  const Result help = run({"params", "--help"});
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("then each --params FILE in its order,\nthen --set in command-line order"), std::string::npos);
}

TEST(ParamsFile, AppliesBeforeSetAndNamesFileAndLine) {
  const std::string scenario = (kScenarios / "follow_leader").string();
  const fs::path dir = out_dir("file");
  const fs::path best = write(dir / "best.yaml", "# from a tuner\nframes: 2\ntracker: { particles_per_cell: 20 }\n");
  const fs::path a = dir / "a", b = dir / "b";
  ASSERT_NE(run({"run", scenario, "--params", best.string(), "--no-report", "--out", a.string()}).code, 2);
  EXPECT_EQ(metrics(a)["frames"], 2);
  // --set applies after every --params file, whatever their places on the line.
  ASSERT_NE(run({"run", scenario, "--set", "frames=3", "--params", best.string(), "--no-report", "--out", b.string()}).code, 2);
  EXPECT_EQ(metrics(b)["frames"], 3);

  const fs::path bad = write(dir / "bad.yaml", "frames: 2\ntracker:\n  particles_per_cell: 0\n");
  const Result r = run({"run", scenario, "--params", bad.string(), "--out", (dir / "c").string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "pgt run: error: " + bad.string() + ":3: tracker.particles_per_cell: must be in [1, 65535], got 0\n");
  const fs::path twice = write(dir / "twice.yaml", "frames: 2\nframes: 3\n");
  EXPECT_EQ(run({"run", scenario, "--params", twice.string(), "--out", (dir / "c").string()}).err,
            "pgt run: error: " + twice.string() + ":2: frames: given twice (first on line 1)\n");
  EXPECT_EQ(run({"run", scenario, "--params", (dir / "none.yaml").string(), "--out", (dir / "c").string()}).code, 2);
  EXPECT_FALSE(fs::exists(dir / "c" / "metrics.json"));
}

TEST(ParamsFile, SweepPlansCarryItsEntriesBeforeTheSets) {
  const std::string scenario = (kScenarios / "follow_leader").string();
  const fs::path dir = out_dir("sweep");
  const fs::path best = write(dir / "best.yaml", "tracker.seed: 5\nstereo.sensor: ideal\n");
  const fs::path plan = dir / "plan.json";
  ASSERT_EQ(run({"sweep", scenario, "--param", "tracker.particles_per_cell=10,20", "--set", "tracker.seed=6", "--params",
                 best.string(), "--frames", "2", "--out", (dir / "out").string(), "--plan", plan.string()})
                .code,
            0);
  std::ifstream in(plan);
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["sets"], nlohmann::json::parse(R"([["tracker.seed", "5"], ["stereo.sensor", "ideal"], ["tracker.seed", "6"]])"));
  const fs::path bad = write(dir / "bad.yaml", "tracker.seed: 5\nstereo.sensor: lidar\n");
  const Result r = run({"sweep", scenario, "--param", "tracker.particles_per_cell=10", "--params", bad.string(), "--out",
                        (dir / "bad_out").string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "pgt sweep: error: " + bad.string() + ":2: stereo.sensor: expected stereo or ideal, got 'lidar'\n");
}

TEST(Seeds, SixtyFourBitSeedRunsEndToEnd) {
  const std::string scenario = (kScenarios / "follow_leader").string();
  const fs::path out = out_dir("seed_2_40");
  const Result r = run({"run", scenario, "--frames", "3", "--seed", "1099511627776", "--no-report", "--out", out.string()});
  ASSERT_NE(r.code, 2) << r.err;
  EXPECT_EQ(metrics(out)["seed"].get<std::uint64_t>(), 1099511627776ull);
}

TEST(Seeds, NegativeOrOverflowingSeedsAreBadInput) {
  const std::string scenario = (kScenarios / "follow_leader").string();
  const fs::path out = out_dir("bad_seed");
  const Result negative = run({"run", scenario, "--set", "tracker.seed=-1", "--out", out.string()});
  EXPECT_EQ(negative.code, 2);
  EXPECT_EQ(negative.err, "pgt run: error: --set tracker.seed: must not be negative (an unsigned 64-bit integer), got '-1'\n");
  const Result flag = run({"run", scenario, "--seed", "-1", "--out", out.string()});
  EXPECT_EQ(flag.code, 2);
  EXPECT_EQ(flag.err.rfind("pgt run: error: --seed: must not be negative", 0), 0u) << flag.err;
  EXPECT_EQ(run({"run", scenario, "--seed", "18446744073709551616", "--out", out.string()}).code, 2);
  EXPECT_EQ(run({"sweep", scenario, "--seeds", "18446744073709551616", "--out", out.string()}).code, 2);
  EXPECT_FALSE(fs::exists(out / "metrics.json"));
}

}  // namespace
}  // namespace pgt::eval
