// Runs the truth command in-process (its function, the same code path as `pgt truth`).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "evaluation/cli/commands.h"
#include "tests/evaluation/test_files.h"

namespace pgt::eval {
namespace {

const std::filesystem::path kScenarios = std::filesystem::path(PGT_SOURCE_DIR) / "scenarios";

std::filesystem::path out_dir(const std::string& name) { return testing::scratch_dir("truth", name); }
std::string read(const std::filesystem::path& p) { return testing::read_text(p); }

TEST(TruthCommand, WritesCsvsAndRepeatsExactly) {
  const auto a = out_dir("a"), b = out_dir("b");
  const std::string scenario = (kScenarios / "urban_mixed").string();
  ASSERT_EQ(pgt_main({"truth", scenario, "--frames", "40", "--set", "odometry.speed_noise_mps=0.2", "--out", a.string()}), 0);
  ASSERT_EQ(pgt_main({"truth", scenario, "--frames", "40", "--set", "odometry.speed_noise_mps=0.2", "--out", b.string()}), 0);
  const std::string truth = read(a / "truth.csv");
  EXPECT_EQ(truth, read(b / "truth.csv"));
  EXPECT_EQ(read(a / "odometry.csv"), read(b / "odometry.csv"));
  EXPECT_EQ(truth.substr(0, truth.find('\n')),
            "frame,time,id,type,x,z,heading_deg,speed_mps,vx,vz,length,width,height,key,subtype,world_x,world_y");
  for (const char* expected : {",parked,parked_vehicle,", ",sign,static_obstacle,", ",standing_1,pedestrian,",
                               ",out_1,vehicle,", ",in_1,vehicle,"}) {
    EXPECT_NE(truth.find(expected), std::string::npos) << expected;
  }
  const std::string odometry = read(a / "odometry.csv");
  EXPECT_EQ(std::count(odometry.begin(), odometry.end(), '\n'), 41);  // header + 40 frames
  // A different seed changes the noisy odometry only.
  const auto c = out_dir("c");
  ASSERT_EQ(pgt_main({"truth", scenario, "--frames", "40", "--seed", "9", "--set", "odometry.speed_noise_mps=0.2", "--out",
                           c.string()}),
            0);
  EXPECT_NE(read(c / "odometry.csv"), odometry);
}

TEST(TruthCommand, BareSumocfg) {
  const auto out = out_dir("bare");
  ASSERT_EQ(pgt_main({"truth", "--sumocfg", (kScenarios / "crossing_135" / "crossing_135.sumocfg").string(), "--frames",
                           "5", "--out", out.string()}),
            0);
  EXPECT_NE(read(out / "truth.csv").find(",crosser,vehicle,"), std::string::npos);  // ego: first to depart
}

// The scenery rows give the key that ids.png holds for each drawn building and POI
// (tests/data/scenery, assembled in PGT_BINARY_DIR/test_data: house 12 m, tower 20 m by its param, shed 8 m by default, lamp 4 m; the
// duplicate house#1 and the flat lawn are not drawn).
TEST(TruthCommand, ListsTheDrawnSceneryWithItsKeys) {
  const auto out = out_dir("scenery");
  ASSERT_EQ(pgt_main({"truth", "--sumocfg", (std::filesystem::path(PGT_BINARY_DIR) / "test_data/scenery/scenery.sumocfg").string(),
                      "--ego", "ego", "--frames", "2", "--out", out.string()}),
            0);
  std::istringstream csv(read(out / "scenery.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "key,kind,id,type,height_m,radius_m,world_x,world_y,outline");
  std::map<std::string, std::vector<std::string>> rows;
  std::set<int> keys;
  while (std::getline(csv, line)) {
    std::vector<std::string> fields;
    std::istringstream row(line);
    for (std::string f; std::getline(row, f, ',');) fields.push_back(f);
    ASSERT_GE(fields.size(), 8u) << line;
    rows[fields[2]] = fields;
    EXPECT_GT(std::stoi(fields[0]), 0);
    EXPECT_TRUE(keys.insert(std::stoi(fields[0])).second) << "duplicate key in " << line;
  }
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows["house"][1], "polygon");
  EXPECT_EQ(rows["house"][4], "12.000");
  EXPECT_EQ(rows["house"][6], "66.000");  // the centre of 60..72 x -8..-20
  EXPECT_EQ(rows["house"][7], "-14.000");
  EXPECT_EQ(rows["house"][8], "60.000 -8.000 72.000 -8.000 72.000 -20.000 60.000 -20.000");
  EXPECT_EQ(rows["tower"][4], "20.000");
  EXPECT_EQ(rows["shed"][4], "8.000");
  EXPECT_EQ(rows["lamp"][1], "poi");
  EXPECT_EQ(rows["lamp"][4], "4.000");
  EXPECT_EQ(rows["lamp"][6], "45.000");
  EXPECT_EQ(rows["lamp"][7], "6.000");
  // A scenario without additional files lists none.
  const auto bare = out_dir("no_scenery");
  ASSERT_EQ(pgt_main({"truth", (kScenarios / "follow_leader").string(), "--frames", "2", "--out", bare.string()}), 0);
  EXPECT_EQ(read(bare / "scenery.csv"), "key,kind,id,type,height_m,radius_m,world_x,world_y,outline\n");
}

void expect_failure(const std::vector<std::string>& args, const std::filesystem::path& out) {
  std::vector<std::string> argv = {"truth"};
  argv.insert(argv.end(), args.begin(), args.end());
  EXPECT_EQ(pgt_main(argv), 2);
  EXPECT_FALSE(std::filesystem::exists(out / "truth.csv"));
  EXPECT_FALSE(std::filesystem::exists(out / "odometry.csv"));
}

TEST(TruthCommand, BadInputExitsTwoAndWritesNothing) {
  const auto out = out_dir("bad");
  const std::string cfg = (kScenarios / "crossing_135" / "crossing_135.sumocfg").string();
  expect_failure({(kScenarios / "missing").string(), "--out", out.string()}, out);
  expect_failure({"--sumocfg", "/nonexistent/x.sumocfg", "--out", out.string()}, out);
  expect_failure({"--sumocfg", cfg, "--ego", "nobody", "--out", out.string()}, out);
  // The crosser leaves its road after ~13 s: 400 frames at 0.05 s are 20 s.
  expect_failure({"--sumocfg", cfg, "--ego", "crosser", "--frames", "400", "--out", out.string()}, out);
  expect_failure({(kScenarios / "follow_leader").string(), "--set", "camera.nope=1", "--out", out.string()}, out);
  expect_failure({(kScenarios / "follow_leader").string()}, out);  // no --out
  expect_failure({(kScenarios / "follow_leader").string(), "--frames", "0", "--out", out.string()}, out);
  expect_failure({(kScenarios / "follow_leader").string(), "--ego", "x", "--out", out.string()}, out);
}

TEST(TruthCommand, Help) { EXPECT_EQ(pgt_main({"truth", "--help"}), 0); }

}  // namespace
}  // namespace pgt::eval
