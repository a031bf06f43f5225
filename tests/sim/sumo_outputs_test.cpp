// SUMO runs for its state: a configuration that names every output SUMO 1.15 can write, at
// absolute paths, relative to itself and behind an output prefix, writes nothing anywhere through
// Simulation or record_tracks (the ego pre-pass); the table of writing options covers every FILE
// option SUMO lists that is not an input.
#include "sim/sumo_outputs.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "sim/simulation.h"

namespace pgt::sim {
namespace {

namespace fs = std::filesystem;
const fs::path kScenarios = fs::path(PGT_SOURCE_DIR) / "scenarios";

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::path(PGT_BINARY_DIR) / "test_tmp" / "sumo_outputs" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void write(const fs::path& file, const std::string& text) { std::ofstream(file) << text; }

std::vector<std::string> listing(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::recursive_directory_iterator(dir)) names.push_back(fs::relative(e.path(), dir).string());
  std::sort(names.begin(), names.end());
  return names;
}

std::set<std::string> scratch_folders() {
  std::set<std::string> out;
  const std::string prefix = "pgt_sumo_" + std::to_string(::getpid()) + "_";
  for (const auto& e : fs::directory_iterator(fs::temp_directory_path()))
    if (e.path().filename().string().rfind(prefix, 0) == 0) out.insert(e.path().string());
  return out;
}

// follow_leader's net and routes, and every writing option of the table but the refused ones, each
// at an absolute path in `out`; one relative output (beside the configuration) and an output prefix;
// SSM devices on every vehicle without a file (SUMO's default: ssm_<id>.xml in the working folder).
fs::path hostile_config(const fs::path& cfg_dir, const fs::path& out) {
  const fs::path fl = kScenarios / "follow_leader";
  std::ostringstream x;
  x << "<configuration>\n  <input>\n    <net-file value=\"" << (fl / "follow_leader.net.xml").string() << "\"/>\n"
    << "    <route-files value=\"" << (fl / "follow_leader.rou.xml").string() << "\"/>\n  </input>\n  <output>\n";
  for (const auto& o : sumo_writing_options()) {
    const std::string name = o.name;
    if (o.silence == SumoSilence::kRefuse || name == "output-prefix" || name == "save-state.times" ||
        name == "save-state.period" || name == "device.ssm.file" || name == "summary-output" || name == "log" || name == "fcd-output")
      continue;
    x << "    <" << name << " value=\"" << (out / (name + ".xml")).string() << "\"/>\n";
  }
  // The forms SUMO's reader takes besides value=: a synonym, the v attribute, text.
  x << "    <summary v=\"" << (out / "summary.xml").string() << "\"/>\n"
    << "    <l>" << (out / "log.txt").string() << "</l>\n"
    << "    <fcd-output>" << (out / "fcd.xml").string() << "</fcd-output>\n"
    << "    <output-prefix value=\"P_\"/>\n"
    << "    <save-state.times value=\"1,2\"/>\n    <save-state.period value=\"1\"/>\n"
    << "    <save-state.prefix value=\"" << (out / "state").string() << "\"/>\n"
    << "  </output>\n  <processing><device.ssm.probability value=\"1\"/></processing>\n"
    << "  <time><end value=\"4\"/></time>\n</configuration>\n";
  const fs::path cfg = cfg_dir / "hostile.sumocfg";
  write(cfg, x.str());
  return cfg;
}

TEST(SumoOutputs, NothingIsWrittenBySimulationOrThePrePass) {
  const fs::path root = fresh_dir("hostile");
  const fs::path out = root / "out", cfg_dir = root / "cfg";
  fs::create_directories(out);
  fs::create_directories(cfg_dir);
  const fs::path cfg = hostile_config(cfg_dir, out);
  const std::set<std::string> scratch_before = scratch_folders();
  SimulationConfig c;
  c.sumocfg = cfg;
  c.ego_id = "ego";
  c.extra_sumo_options = {"--tripinfo-output", (out / "extra_trip.xml").string(), "--stop-output=" + (out / "stop.xml").string(),
                          "-l", (out / "extra_log.txt").string()};
  {
    Simulation sim(c);
    for (int i = 0; i < 40; ++i) sim.next();
  }
  const TrackRecording tracks = record_tracks(c, 10, 10, 1000000);
  EXPECT_FALSE(tracks.steps.empty());
  EXPECT_EQ(listing(out), std::vector<std::string>{});
  EXPECT_EQ(listing(cfg_dir), std::vector<std::string>{"hostile.sumocfg"});
  for (const auto& e : fs::directory_iterator(fs::current_path()))
    EXPECT_NE(e.path().filename().string().rfind("ssm_", 0), 0u) << e.path();
  EXPECT_EQ(scratch_folders(), scratch_before) << "a scratch folder was left behind";
}

TEST(SumoOutputs, OverridesWhatIsSetAndStripsExtraOptions) {
  const fs::path dir = fresh_dir("overrides");
  write(dir / "a.sumocfg",
        "<configuration>\n<output>\n<tripinfo value=\"t.xml\"/>\n<vtk-output v=\"v\"/>\n<save-state.times value=\"3\"/>\n"
        "<fcd-output value=\"\"/>\n<!-- <summary-output value=\"s.xml\"/> -->\n</output>\n</configuration>\n");
  const auto args = silenced_sumo_options(dir / "a.sumocfg", {"--begin", "0", "--emission-output=e.xml", "--netstate", "n.xml"}, "/scratch");
  const std::vector<std::string> expected = {"--begin", "0",
                                             "--netstate-dump", "/dev/null",
                                             "--emission-output", "/dev/null",
                                             "--vtk-output", "/scratch/vtk-output",
                                             "--tripinfo-output", "/dev/null",
                                             "--save-state.times", "",
                                             "--device.ssm.file", "/dev/null",
                                             "--device.toc.file", "/dev/null"};
  EXPECT_EQ(args, expected);
}

// The bench's own SUMO defaults (the lane-change duration) give way to what the configuration or
// the extra options set: by value, v or text, at any depth; an empty value or a comment sets nothing.
TEST(SumoOutputs, AnOptionIsSetByTheConfigurationOrTheExtraOptions) {
  const fs::path dir = fresh_dir("option_set");
  const std::vector<std::string> names = {"lanechange.duration", "lateral-resolution"};
  write(dir / "value.sumocfg", "<configuration><processing><lanechange.duration value=\"2\"/></processing></configuration>\n");
  write(dir / "text.sumocfg", "<configuration>\n<a><b><lateral-resolution>0.8</lateral-resolution></b></a>\n</configuration>\n");
  write(dir / "unset.sumocfg",
        "<configuration>\n<lanechange.duration value=\"\"/>\n<!-- <lateral-resolution v=\"1\"/> -->\n"
        "<lanechange.overtake-right value=\"true\"/>\n</configuration>\n");
  EXPECT_TRUE(sumo_option_set(dir / "value.sumocfg", {}, names));
  EXPECT_TRUE(sumo_option_set(dir / "text.sumocfg", {}, names));
  EXPECT_FALSE(sumo_option_set(dir / "unset.sumocfg", {}, names));
  EXPECT_FALSE(sumo_option_set(dir / "unset.sumocfg", {"--begin", "lanechange.duration"}, names));
  EXPECT_TRUE(sumo_option_set(dir / "unset.sumocfg", {"--lanechange.duration", "0"}, names));
  EXPECT_TRUE(sumo_option_set(dir / "unset.sumocfg", {"--lateral-resolution=0.64"}, names));
  EXPECT_THROW(sumo_option_set(dir / "missing.sumocfg", {}, names), std::runtime_error);
}

TEST(SumoOutputs, AConfigurationThatSavesItselfIsRefusedNamingTheLine) {
  const fs::path dir = fresh_dir("refused");
  write(dir / "a.sumocfg", "<configuration>\n  <input/>\n  <save-config value=\"/tmp/x.cfg\"/>\n</configuration>\n");
  try {
    silenced_sumo_options(dir / "a.sumocfg", {}, "/scratch");
    FAIL() << "not refused";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("a.sumocfg:3: <save-configuration>: SUMO would write that file and stop"), std::string::npos)
        << e.what();
  }
  write(dir / "b.sumocfg", "<configuration>\n<output>\n<summary-output value=\"x\">\n</configuration>\n");
  EXPECT_THROW(silenced_sumo_options(dir / "b.sumocfg", {}, "/scratch"), std::runtime_error);
}

// Every FILE option of the installed SUMO is an input or in the table, and every table name and
// synonym is SUMO's (a newer SUMO's new output fails here, not in a user's folder).
TEST(SumoOutputs, TheTableCoversEveryFileOptionSumoLists) {
  const fs::path dir = fresh_dir("template");
  const fs::path tpl = dir / "template.xml";
  if (std::system(("sumo --save-template '" + tpl.string() + "' >/dev/null 2>&1").c_str()) != 0 || !fs::exists(tpl))
    GTEST_SKIP() << "no sumo binary";
  std::ifstream in(tpl);
  const std::set<std::string> inputs = {
      "configuration-file", "net-file", "route-files", "additional-files", "weight-files", "load-state",
      "fcd-output.filter-edges.input-file", "device.ssm.filter-edges.input-file", "astar.all-distances",
      "astar.landmark-distances", "phemlight-path", "gui-settings-file", "edgedata-files",
      "save-state.prefix", "save-state.files"};  // the last two: what save-state.times/period would write
  std::map<std::string, std::set<std::string>> listed;  // name -> synonyms
  std::set<std::string> files;
  const std::regex line(R"re(<([A-Za-z0-9.\-]+) value="[^"]*"(?: synonymes="([^"]*)")? type="([A-Z\[\]]+)")re");
  for (std::string text; std::getline(in, text);) {
    std::smatch m;
    if (!std::regex_search(text, m, line)) continue;
    std::istringstream synonyms(m[2].str());
    for (std::string s; synonyms >> s;) listed[m[1]].insert(s);
    listed[m[1]];
    if (m[3] == "FILE") files.insert(m[1]);
  }
  ASSERT_GT(files.size(), 40u);
  std::set<std::string> table;
  for (const auto& o : sumo_writing_options()) {
    table.insert(o.name);
    ASSERT_TRUE(listed.count(o.name)) << o.name << " is not a SUMO option";
    std::set<std::string> synonyms(o.synonyms.begin(), o.synonyms.end());
    EXPECT_EQ(synonyms, listed[o.name]) << o.name;
  }
  for (const std::string& f : files) EXPECT_TRUE(inputs.count(f) || table.count(f)) << f << " writes a file and is not silenced";
}

}  // namespace
}  // namespace pgt::sim

namespace pgt::sim {
namespace {

// A configuration that ends at t = 1e9 s with a flow that never stops, its first vehicle departing
// at `first_depart_s`.
fs::path endless_config(const fs::path& dir, double first_depart_s) {
  const fs::path fl = kScenarios / "follow_leader";
  write(dir / "endless.rou.xml",
        "<routes>\n  <vType id=\"car\" length=\"4.5\" sigma=\"0\"/>\n  <route id=\"r\" edges=\"road\"/>\n"
        "  <flow id=\"f\" type=\"car\" route=\"r\" begin=\"" + std::to_string(first_depart_s) + "\" end=\"1e9\" period=\"1\"/>\n</routes>\n");
  write(dir / "endless.sumocfg", "<configuration>\n  <input><net-file value=\"" + (fl / "follow_leader.net.xml").string() +
                                     "\"/><route-files value=\"endless.rou.xml\"/></input>\n  <time><end value=\"1e9\"/></time>\n</configuration>\n");
  return dir / "endless.sumocfg";
}

// The ego pre-pass stops at its horizon (the configuration's end is far), at its bound of
// actor-steps, and when no actor appears within the wait for the ego; each says so.
TEST(PrePassBounds, HorizonActorStepsAndWaitBoundAnEndlessConfiguration) {
  const fs::path dir = fresh_dir("endless");
  SimulationConfig c;
  c.sumocfg = endless_config(dir, 0);
  const TrackRecording horizon = record_tracks(c, 5.0, 5.0, 1'000'000);
  EXPECT_TRUE(horizon.horizon_reached);
  EXPECT_TRUE(horizon.limit_reached.empty()) << horizon.limit_reached;
  EXPECT_NEAR(horizon.steps.back().time_s, horizon.steps.front().time_s + 5.0, 0.051);
  const TrackRecording samples = record_tracks(c, 1e6, 1e6, 200);
  EXPECT_FALSE(samples.horizon_reached);
  EXPECT_NE(samples.limit_reached.find("actor-steps (limit 200: docs/limits.md)"), std::string::npos) << samples.limit_reached;
  std::size_t kept = 0;
  for (const auto& step : samples.steps) kept += step.actors.size();
  EXPECT_GT(kept, 200u);
  EXPECT_LT(kept, 300u);  // one step past the bound at most (a few vehicles a step here)

  SimulationConfig late;
  late.sumocfg = endless_config(fresh_dir("endless_late"), 500);
  late.max_wait_for_ego_s = 20;
  const TrackRecording waited = record_tracks(late, 1e6, 1e6, 1'000'000);
  EXPECT_NE(waited.limit_reached.find("no vehicle or person appeared in the first 20 s"), std::string::npos) << waited.limit_reached;
  EXPECT_LE(waited.steps.size(), 402u);
}

}  // namespace
}  // namespace pgt::sim
