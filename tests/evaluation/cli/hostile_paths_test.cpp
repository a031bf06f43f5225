// Paths are user data: an --out that holds a newline and a gnuplot command, '%' (a printf and an
// ffmpeg pattern), quotes and a backquote, or ':' must reach no interpreter, and the run must
// write all of its outputs there (the hardening issue's first and third findings).
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "evaluation/cli/commands.h"
#include "evaluation/io/process.h"
#include "tests/evaluation/test_files.h"

namespace pgt::eval {
namespace {

namespace fs = std::filesystem;
const fs::path kScenarios = fs::path(PGT_SOURCE_DIR) / "scenarios";

class HostilePath : public ::testing::TestWithParam<std::string> {};

TEST_P(HostilePath, RunsToTheEndAndRunsNothingFromThePath) {
  const fs::path root = testing::scratch_dir("hostile", std::to_string(std::hash<std::string>{}(GetParam())));
  fs::create_directories(root);
  const fs::path marker = root / "PWNED";
  // What a gnuplot line break would run, and what a shell would expand.
  std::string name = GetParam();
  const std::string injected = "system(\"touch " + marker.string() + "\")";
  const auto at = name.find("INJECT");
  if (at != std::string::npos) name.replace(at, 6, injected);
  const fs::path out = root / name;
  const int code = pgt_main({"run", (kScenarios / "follow_leader").string(), "--frames", "12", "--no-cache", "--out", out.string()});
  EXPECT_TRUE(code == 0 || code == 1) << "exit " << code;
  EXPECT_FALSE(fs::exists(marker)) << "the path ran as a command";
  for (const char* f : {"metrics.json", "frames.csv", "tracks.csv", "report.html", "timing.png", "particles.png", "panels.mp4"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
}

INSTANTIATE_TEST_SUITE_P(Paths, HostilePath,
                         ::testing::Values("x\nINJECT\n", "rate 50%", "run%d", "it''s `id` $(id)", "a:b", "x'\nINJECT\n'"));

}  // namespace
}  // namespace pgt::eval

namespace pgt::eval {
namespace {

// A full disk is a fault (exit 2), not a failed check, and leaves nothing behind: every image is
// encoded in memory and written with a checked write. Needs root to mount a 1 MiB tmpfs.
TEST(FullDisk, IsAFaultAndLeavesNothing) {
  const fs::path mount = fs::path(PGT_BINARY_DIR) / "test_tmp" / "hostile" / "full_disk";
  succeeds({"umount", mount.string()});  // a mount an interrupted earlier run left
  testing::scratch_dir("hostile", "full_disk");
  fs::create_directories(mount);
  if (::geteuid() != 0 || !succeeds({"mount", "-t", "tmpfs", "-o", "size=1M", "tmpfs", mount.string()}))
    GTEST_SKIP() << "needs root and tmpfs";
  struct Unmount {  // on every way out of the test, failed assertions included
    fs::path at;
    ~Unmount() { succeeds({"umount", at.string()}); }
  } unmount{mount};
  const fs::path out = mount / "out";
  const int code = pgt_main({"run", (kScenarios / "follow_leader").string(), "--frames", "12", "--no-cache", "--out", out.string()});
  std::vector<std::string> left;
  std::error_code ignored;
  if (fs::exists(out))
    for (const auto& entry : fs::directory_iterator(out, ignored)) left.push_back(entry.path().filename().string());
  EXPECT_EQ(code, 2);
  EXPECT_TRUE(left.empty()) << left.front();
}

}  // namespace
}  // namespace pgt::eval

namespace pgt::eval {
namespace {

// SUMO runs for its state (sim/sumo_outputs.h): a configuration naming outputs at absolute paths,
// beside itself and behind an output prefix makes no command write any of them: not run (with the
// sensor cache), truth, nor render with the automatic ego's pre-pass.
TEST(SumoOutputs, NoCommandWritesWhatTheConfigurationNames) {
  const fs::path root = testing::scratch_dir("hostile", "sumo_outputs");
  const fs::path elsewhere = root / "elsewhere", cfg_dir = root / "cfg";
  fs::create_directories(elsewhere);
  fs::create_directories(cfg_dir);
  const fs::path fl = kScenarios / "follow_leader", cfg = cfg_dir / "city.sumocfg";
  std::ofstream(cfg) << "<configuration>\n  <input>\n    <net-file value=\"" << (fl / "follow_leader.net.xml").string()
                     << "\"/>\n    <route-files value=\"" << (fl / "follow_leader.rou.xml").string() << "\"/>\n  </input>\n"
                     << "  <output>\n    <summary-output value=\"" << (elsewhere / "summary.xml").string() << "\"/>\n"
                     << "    <tripinfo-output value=\"" << (elsewhere / "trips.xml").string() << "\"/>\n"
                     << "    <fcd-output value=\"" << (elsewhere / "fcd.xml").string() << "\"/>\n"
                     << "    <vehroutes value=\"routes_beside.xml\"/>\n"
                     << "    <output-prefix value=\"P_\"/>\n"
                     << "    <statistic-output value=\"stats.xml\"/>\n"
                     << "    <save-state.times value=\"1\"/>\n    <save-state.prefix value=\"" << (elsewhere / "state").string() << "\"/>\n"
                     << "  </output>\n  <report><log value=\"" << (elsewhere / "sumo.log").string() << "\"/>\n"
                     << "    <message-log value=\"" << (elsewhere / "messages.log").string() << "\"/></report>\n"
                     << "  <time><end value=\"30\"/></time>\n</configuration>\n";
  const std::vector<std::vector<std::string>> commands = {
      {"run", "--sumocfg", cfg.string(), "--ego", "ego", "--frames", "4", "--no-report", "--out", (root / "run").string()},
      {"truth", "--sumocfg", cfg.string(), "--ego", "ego", "--frames", "4", "--out", (root / "truth").string()},
      {"render", "--sumocfg", cfg.string(), "--frame", "3", "--out", (root / "render").string()},
  };
  for (const auto& command : commands) {
    EXPECT_EQ(pgt_main(command), 0) << command.front();
    std::vector<std::string> written;
    for (const auto& e : fs::recursive_directory_iterator(elsewhere)) written.push_back(e.path().string());
    for (const auto& e : fs::recursive_directory_iterator(cfg_dir))
      if (e.path() != cfg) written.push_back(e.path().string());
    EXPECT_TRUE(written.empty()) << command.front() << " wrote " << written.front();
  }
}

}  // namespace
}  // namespace pgt::eval
