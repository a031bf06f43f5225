// Runs the truth command in-process (its function, the same code path as `pgt truth`).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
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
