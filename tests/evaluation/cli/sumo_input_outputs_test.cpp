// Outputs named inside the files SUMO reads (sim/sumo_staging.h): a configuration whose additional
// file (and the one it includes) carries detectors, meandata and a calibrator at absolute and
// relative paths, and whose route file gives a vehicle an SSM device file, makes no command write
// any of them: not run (recording the sensor cache), truth, nor render with the automatic ego's
// pre-pass. A configuration whose include cycles is refused when the scenario is read (exit 2).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "evaluation/cli/commands.h"
#include "tests/evaluation/test_files.h"

namespace pgt::eval {
namespace {

namespace fs = std::filesystem;
const fs::path kScenarios = fs::path(PGT_SOURCE_DIR) / "scenarios";

void write(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  std::ofstream(file) << text;
}

std::vector<std::string> written_besides(const fs::path& dir, const std::vector<fs::path>& inputs) {
  std::vector<std::string> out;
  if (!fs::exists(dir)) return out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file() && std::find(inputs.begin(), inputs.end(), e.path()) == inputs.end())
      out.push_back(e.path().string());
  return out;
}

TEST(SumoInputOutputs, NoCommandWritesWhatTheInputFilesName) {
  const fs::path root = testing::scratch_dir("hostile", "sumo_input_outputs");
  const fs::path elsewhere = root / "elsewhere", cfg_dir = root / "cfg";
  fs::create_directories(elsewhere);
  const fs::path fl = kScenarios / "follow_leader";
  const auto at = [&](const std::string& name) { return (elsewhere / name).string(); };
  write(cfg_dir / "city.rou.xml",
        "<routes>\n  <vType id=\"car\" vClass=\"passenger\" length=\"4.5\" width=\"1.8\" maxSpeed=\"20\" sigma=\"0\"/>\n"
        "  <route id=\"r\" edges=\"road\"/>\n"
        "  <vehicle id=\"ego\" type=\"car\" route=\"r\" depart=\"0\" departPos=\"20\" departSpeed=\"5.5556\">\n"
        "    <param key=\"has.ssm.device\" value=\"true\"/>\n    <param key=\"device.ssm.file\" value=\"" + at("ssm.xml") +
        "\"/>\n  </vehicle>\n"
        "  <vehicle id=\"leader\" type=\"car\" route=\"r\" depart=\"0\" departPos=\"36.5\" departSpeed=\"5.5556\"/>\n</routes>\n");
  write(cfg_dir / "city.add.xml",
        "<additional>\n  <e1Detector id=\"e1\" lane=\"road_0\" pos=\"50\" freq=\"1\" file=\"" + at("e1.xml") + "\"/>\n"
        "  <edgeData id=\"ed\" period=\"1\" file=\"edges_beside.xml\"/>\n  <include href=\"more/dets.add.xml\"/>\n</additional>\n");
  write(cfg_dir / "more" / "dets.add.xml",
        "<additional>\n  <laneAreaDetector id=\"e2\" lane=\"road_0\" pos=\"30\" length=\"50\" freq=\"1\" file=\"" + at("e2.xml") +
        "\"/>\n  <calibrator id=\"c\" edge=\"road\" pos=\"100\" output=\"calibrator_beside.xml\"/>\n</additional>\n");
  const fs::path cfg = cfg_dir / "city.sumocfg";
  write(cfg, "<configuration>\n  <input>\n    <net-file value=\"" + (fl / "follow_leader.net.xml").string() +
                 "\"/>\n    <route-files value=\"city.rou.xml\"/>\n    <additional-files value=\"city.add.xml\"/>\n"
                 "  </input>\n  <time><end value=\"30\"/></time>\n</configuration>\n");
  const std::vector<fs::path> inputs = {cfg, cfg_dir / "city.rou.xml", cfg_dir / "city.add.xml", cfg_dir / "more" / "dets.add.xml"};
  const std::vector<std::vector<std::string>> commands = {
      {"run", "--sumocfg", cfg.string(), "--ego", "ego", "--frames", "4", "--no-report", "--cache", (root / "cache").string(),
       "--out", (root / "run").string()},
      {"truth", "--sumocfg", cfg.string(), "--ego", "ego", "--frames", "4", "--out", (root / "truth").string()},
      {"render", "--sumocfg", cfg.string(), "--frame", "3", "--out", (root / "render").string()},
  };
  for (const auto& command : commands) {
    EXPECT_EQ(pgt_main(command), 0) << command.front();
    std::vector<std::string> written = written_besides(elsewhere, {});
    for (const auto& w : written_besides(cfg_dir, inputs)) written.push_back(w);
    EXPECT_TRUE(written.empty()) << command.front() << " wrote " << written.front();
  }
}

TEST(SumoInputOutputs, AnIncludeCycleIsRefusedWhenTheScenarioIsRead) {
  const fs::path root = testing::scratch_dir("hostile", "sumo_include_cycle");
  const fs::path fl = kScenarios / "follow_leader";
  write(root / "a.add.xml", "<additional>\n  <include href=\"a.add.xml\"/>\n</additional>\n");
  write(root / "c.sumocfg", "<configuration><input><net-file value=\"" + (fl / "follow_leader.net.xml").string() +
                                "\"/><route-files value=\"" + (fl / "follow_leader.rou.xml").string() +
                                "\"/><additional-files value=\"a.add.xml\"/></input></configuration>\n");
  ::testing::internal::CaptureStderr();
  const int code = pgt_main({"run", "--sumocfg", (root / "c.sumocfg").string(), "--ego", "ego", "--frames", "2", "--no-report",
                             "--no-cache", "--out", (root / "out").string()});
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(code, 2);
  EXPECT_NE(err.find((root / "a.add.xml").string() + ":2: <include href>: includes " + (root / "a.add.xml").string()),
            std::string::npos) << err;
  EXPECT_FALSE(fs::exists(root / "out"));
}

}  // namespace
}  // namespace pgt::eval
