// Outputs named inside the files SUMO reads (sim/sumo_staging.h): a real configuration whose
// additional files (one included from another) carry every kind of detector, meandata, probe and
// calibrator, and whose route file gives a type and a vehicle an SSM device file, writes 14 files
// when plain `sumo` runs it and none through Simulation or record_tracks; the staged copies point
// at /dev/null; include cycles and external entities are refused naming file and line.
#include "sim/sumo_staging.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

#include "sim/simulation.h"
#include "sim/sumo_outputs.h"

namespace pgt::sim {
namespace {

namespace fs = std::filesystem;
const fs::path kScenarios = fs::path(PGT_SOURCE_DIR) / "scenarios";

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::path(PGT_BINARY_DIR) / "test_tmp" / "sumo_staging" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void write(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  std::ofstream(file) << text;
}

std::string read(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> listing(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::recursive_directory_iterator(dir)) names.push_back(fs::relative(e.path(), dir).string());
  std::sort(names.begin(), names.end());
  return names;
}

// follow_leader's net; routes beside the configuration giving the type and the leader SSM files
// (one absolute in `out`, one relative: beside the route file); an additional file with e1 (both
// names), e2 (both names), instant e1, edge and lane meandata, a route probe and a type probe, and
// an included one (in sub/) with an e3 detector, a calibrator's output and an e1 with a relative
// file (beside the included file).
fs::path detector_config(const fs::path& cfg_dir, const fs::path& out) {
  const fs::path fl = kScenarios / "follow_leader";
  auto o = [&](const std::string& name) { return (out / name).string(); };
  write(cfg_dir / "routes.rou.xml",
        "<routes>\n"
        "  <vType id=\"car\" vClass=\"passenger\" length=\"4.5\" width=\"1.8\" maxSpeed=\"20\" sigma=\"0\" speedDev=\"0\">\n"
        "    <param key=\"has.ssm.device\" value=\"true\"/>\n"
        "    <param key=\"device.ssm.file\" value=\"" + o("ssm_type.xml") + "\"/>\n  </vType>\n"
        "  <route id=\"r\" edges=\"road\"/>\n"
        "  <vehicle id=\"ego\" type=\"car\" route=\"r\" depart=\"0\" departPos=\"20\" departSpeed=\"5.5556\"/>\n"
        "  <vehicle id=\"leader\" type=\"car\" route=\"r\" depart=\"0\" departPos=\"36.5\" departSpeed=\"5.5556\">\n"
        "    <param key=\"device.ssm.file\" value=\"ssm_leader.xml\"/>\n  </vehicle>\n"
        "</routes>\n");
  write(cfg_dir / "dets.add.xml",
        "<additional>\n"
        "  <e1Detector id=\"e1\" lane=\"road_0\" pos=\"50\" freq=\"1\" file=\"" + o("e1.xml") + "\"/>\n"
        "  <inductionLoop id=\"il\" lane=\"road_0\" pos=\"60\" freq=\"1\" file=\"" + o("il.xml") + "\"/>\n"
        "  <e2Detector id=\"e2\" lane=\"road_0\" pos=\"30\" length=\"50\" freq=\"1\" file=\"" + o("e2.xml") + "\"/>\n"
        "  <laneAreaDetector id=\"lad\" lane=\"road_0\" pos=\"40\" length=\"50\" freq=\"1\" file=\"" + o("lad.xml") + "\"/>\n"
        "  <instantInductionLoop id=\"iil\" lane=\"road_0\" pos=\"45\" file=\"" + o("iil.xml") + "\"/>\n"
        "  <edgeData id=\"ed\" period=\"1\" file=\"" + o("edge.xml") + "\"/>\n"
        "  <laneData id=\"ld\" period=\"1\" file=\"" + o("lane.xml") + "\"/>\n"
        "  <routeProbe id=\"rp\" edge=\"road\" period=\"1\" file=\"" + o("rp.xml") + "\"/>\n"
        "  <vTypeProbe id=\"vtp\" type=\"\" period=\"1\" file=\"" + o("vtp.xml") + "\"/>\n"
        "  <include href=\"sub/inner.add.xml\"/>\n"
        "</additional>\n");
  write(cfg_dir / "sub" / "inner.add.xml",
        "<additional>\n"
        "  <entryExitDetector id=\"e3\" freq=\"1\" file=\"" + o("e3.xml") + "\">\n"
        "    <detEntry lane=\"road_0\" pos=\"10\"/>\n    <detExit lane=\"road_0\" pos=\"200\"/>\n  </entryExitDetector>\n"
        "  <calibrator id=\"cal\" edge=\"road\" pos=\"100\" output=\"" + o("cal.xml") + "\"/>\n"
        "  <e1Detector id=\"rel\" lane=\"road_0\" pos=\"70\" freq=\"1\" file=\"rel_e1.xml\"/>\n"
        "</additional>\n");
  write(cfg_dir / "main.sumocfg",
        "<configuration>\n  <input>\n    <net-file value=\"" + (fl / "follow_leader.net.xml").string() + "\"/>\n"
        "    <route-files value=\"routes.rou.xml\"/>\n    <additional-files value=\"dets.add.xml\"/>\n  </input>\n"
        "  <time><end value=\"4\"/></time>\n</configuration>\n");
  return cfg_dir / "main.sumocfg";
}

const std::vector<std::string> kWritten = {"cal.xml", "e1.xml", "e2.xml", "e3.xml", "edge.xml", "iil.xml", "il.xml",
                                           "lad.xml", "lane.xml", "rp.xml", "ssm_type.xml", "vtp.xml"};

std::set<std::string> scratch_folders() {
  std::set<std::string> out;
  const std::string prefix = "pgt_sumo_" + std::to_string(::getpid()) + "_";
  for (const auto& e : fs::directory_iterator(fs::temp_directory_path()))
    if (e.path().filename().string().rfind(prefix, 0) == 0) out.insert(e.path().string());
  return out;
}

// The control: plain sumo writes every file the configuration names (so the check below can fail).
TEST(SumoStaging, PlainSumoWritesWhatTheInputFilesName) {
  const fs::path root = fresh_dir("plain");
  const fs::path out = root / "out", cfg_dir = root / "cfg";
  fs::create_directories(out);
  const fs::path cfg = detector_config(cfg_dir, out);
  if (std::system(("cd '" + root.string() + "' && sumo -c '" + cfg.string() + "' --no-step-log >/dev/null 2>&1").c_str()) != 0)
    GTEST_SKIP() << "no sumo binary, or it failed on the configuration";
  EXPECT_EQ(listing(out), kWritten);
  EXPECT_TRUE(fs::exists(cfg_dir / "sub" / "rel_e1.xml"));
  EXPECT_TRUE(fs::exists(cfg_dir / "ssm_leader.xml"));
}

TEST(SumoStaging, NothingIsWrittenBySimulationOrThePrePass) {
  const fs::path root = fresh_dir("bench");
  const fs::path out = root / "out", cfg_dir = root / "cfg";
  fs::create_directories(out);
  const fs::path cfg = detector_config(cfg_dir, out);
  const std::vector<std::string> inputs_before = listing(cfg_dir);
  const std::set<std::string> scratch_before = scratch_folders();
  SimulationConfig c;
  c.sumocfg = cfg;
  c.ego_id = "ego";
  {
    Simulation sim(c);
    for (int i = 0; i < 60; ++i) sim.next();
    EXPECT_FALSE(sim.next().actors.empty()) << "the staged configuration lost its vehicles";
  }
  const TrackRecording tracks = record_tracks(c, 10, 10, 1000000);
  EXPECT_FALSE(tracks.steps.empty());
  EXPECT_EQ(listing(out), std::vector<std::string>{});
  EXPECT_EQ(listing(cfg_dir), inputs_before);
  for (const auto& e : fs::directory_iterator(fs::current_path()))
    EXPECT_NE(e.path().filename().string().rfind("ssm_", 0), 0u) << e.path();
  EXPECT_EQ(scratch_folders(), scratch_before) << "a scratch folder was left behind";
}

// The list of what the files name, with their lines, and the staged copies on SUMO's command line.
TEST(SumoStaging, StagedCopiesPointAtDevNullAndKeepInputsAbsolute) {
  const fs::path root = fresh_dir("copies");
  const fs::path out = root / "out", cfg_dir = root / "cfg";
  const fs::path cfg = detector_config(cfg_dir, out);
  const std::vector<NamedOutput> named = outputs_in_sumo_inputs(cfg);
  ASSERT_EQ(named.size(), 14u);
  EXPECT_EQ(named[0].file, cfg_dir / "routes.rou.xml");
  EXPECT_EQ(named[0].line, 4);
  EXPECT_EQ(named[0].element, "param key=\"device.ssm.file\"");
  EXPECT_EQ(named[1].value, "ssm_leader.xml");
  EXPECT_EQ(named.back().file, cfg_dir / "sub" / "inner.add.xml");
  EXPECT_EQ(named.back().element, "e1Detector");
  EXPECT_EQ(named.back().value, "rel_e1.xml");

  const fs::path staging = root / "staging";
  const std::vector<std::string> args = staged_sumo_inputs(cfg, {"--begin", "0", "-a", "dets.add.xml"}, staging);
  // The extra option's relative additional file is the working folder's: not found there, passed on
  // as it is (SUMO names it); the configuration's route file is staged.
  ASSERT_EQ(args.size(), 6u);
  EXPECT_EQ(args[2], "-a");
  EXPECT_EQ(args[4], "--route-files");
  const std::string routes = read(args[5]);
  EXPECT_EQ(routes.find(out.string()), std::string::npos) << routes;
  EXPECT_NE(routes.find("key=\"device.ssm.file\" value=\"/dev/null\""), std::string::npos) << routes;

  const std::vector<std::string> cfg_args = staged_sumo_inputs(cfg, {}, staging);
  ASSERT_EQ(cfg_args.size(), 4u);
  EXPECT_EQ(cfg_args[0], "--route-files");
  EXPECT_EQ(cfg_args[2], "--additional-files");
  const std::string dets = read(cfg_args[3]);
  EXPECT_EQ(dets.find(out.string()), std::string::npos) << dets;
  // The include points at the staged copy of sub/inner.add.xml, which points nowhere.
  const auto href = dets.find("href=\"");
  ASSERT_NE(href, std::string::npos);
  const std::string inner_copy = dets.substr(href + 6, dets.find('"', href + 6) - href - 6);
  EXPECT_EQ(fs::path(inner_copy).parent_path(), staging);
  const std::string inner = read(inner_copy);
  EXPECT_EQ(inner.find("rel_e1.xml"), std::string::npos) << inner;
  EXPECT_NE(inner.find("<detEntry lane=\"road_0\" pos=\"10\">"), std::string::npos) << inner;

  // A configuration whose files name nothing is loaded as it is: no copy, no option.
  write(root / "plain" / "p.sumocfg",
        "<configuration><input><net-file value=\"" + (kScenarios / "follow_leader" / "follow_leader.net.xml").string() +
            "\"/><route-files value=\"" + (kScenarios / "follow_leader" / "follow_leader.rou.xml").string() +
            "\"/></input></configuration>\n");
  EXPECT_EQ(staged_sumo_inputs(root / "plain" / "p.sumocfg", {"--begin", "0"}, root / "plain_staging"),
            (std::vector<std::string>{"--begin", "0"}));
  EXPECT_FALSE(fs::exists(root / "plain_staging"));
}

// Other members of the class: a timed event's dest, an actuated light's detector file, a person's
// device param, the synonyms and text forms of the configuration's input options; files that say
// NUL write nothing.
TEST(SumoStaging, OtherOutputsAndForms) {
  const fs::path dir = fresh_dir("forms");
  write(dir / "t.add.xml",
        "<additional>\n"
        "  <timedEvent type=\"SaveTLSStates\" source=\"j\" dest=\"/tmp/tls.xml\"/>\n"
        "  <tlLogic id=\"j\" programID=\"a\" type=\"actuated\">\n    <param key=\"file\" value=\"det.xml\"/>\n  </tlLogic>\n"
        "  <person id=\"p\" depart=\"0\"><param key=\"device.toc.file\" value=\"toc.xml\"/></person>\n"
        "  <vType id=\"x\"><param key=\"file\" value=\"not_an_output\"/></vType>\n"
        "  <e1Detector id=\"n\" lane=\"l\" pos=\"1\" file=\"NUL\"/>\n"
        "</additional>\n");
  const std::vector<NamedOutput> named = outputs_named_in(dir / "t.add.xml");
  ASSERT_EQ(named.size(), 3u);
  EXPECT_EQ(named[0].element, "timedEvent");
  EXPECT_EQ(named[0].attribute, "dest");
  EXPECT_EQ(named[1].element, "param key=\"file\"");
  EXPECT_EQ(named[1].line, 4);
  EXPECT_EQ(named[2].element, "param key=\"device.toc.file\"");
  // The configuration gives the file through a synonym with v=, or as text.
  write(dir / "a.sumocfg", "<configuration><additional v=\"t.add.xml\"/></configuration>\n");
  EXPECT_EQ(outputs_in_sumo_inputs(dir / "a.sumocfg").size(), 3u);
  write(dir / "b.sumocfg", "<configuration><input><additional-files>x.xml, t.add.xml</additional-files></input></configuration>\n");
  EXPECT_EQ(outputs_in_sumo_inputs(dir / "b.sumocfg").size(), 3u);
  // Or the bench's extra options do (-a, --additional-files=), relative to the working folder.
  write(dir / "c.sumocfg", "<configuration/>\n");
  EXPECT_EQ(outputs_in_sumo_inputs(dir / "c.sumocfg", {"--additional-files=" + (dir / "t.add.xml").string()}).size(), 3u);
  EXPECT_EQ(outputs_in_sumo_inputs(dir / "c.sumocfg", {"-a", (dir / "t.add.xml").string()}).size(), 3u);
}

void expect_refused(const fs::path& cfg, const std::string& text) {
  try {
    check_sumo_outputs(cfg);
    ADD_FAILURE() << cfg << " not refused";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
  }
}

TEST(SumoStaging, IncludeCyclesAndExternalEntitiesAreRefusedNamingFileAndLine) {
  const fs::path dir = fresh_dir("refused");
  write(dir / "a.add.xml", "<additional>\n  <include href=\"b.add.xml\"/>\n</additional>\n");
  write(dir / "b.add.xml", "<additional>\n\n  <include href=\"a.add.xml\"/>\n</additional>\n");
  write(dir / "cycle.sumocfg", "<configuration><additional-files value=\"a.add.xml\"/></configuration>\n");
  expect_refused(dir / "cycle.sumocfg", (dir / "b.add.xml").string() + ":3: <include href>: includes " +
                                            (dir / "a.add.xml").string() + ", which includes it again");
  write(dir / "e.add.xml",
        "<?xml version=\"1.0\"?>\n<!DOCTYPE additional [\n<!ENTITY dets SYSTEM \"dets.xml\">\n]>\n<additional>&dets;</additional>\n");
  write(dir / "entity.sumocfg", "<configuration><additional-files value=\"e.add.xml\"/></configuration>\n");
  expect_refused(dir / "entity.sumocfg", (dir / "e.add.xml").string() + ":3: <!ENTITY dets SYSTEM \"dets.xml\">: an external entity");
  write(dir / "m.rou.xml", "<routes>\n<vehicle id=\"v\">\n</routes>\n");
  write(dir / "malformed.sumocfg", "<configuration><route-files value=\"m.rou.xml\"/></configuration>\n");
  expect_refused(dir / "malformed.sumocfg", (dir / "m.rou.xml").string() + ":3: not well-formed XML");
}

// SUMO's own game configurations (cross, A10KW, bs3Dosm, ...) all load input_additional.add.xml,
// which writes netstate.xml and tlsstate.xml beside itself: a copy of cross writes neither.
TEST(SumoStaging, SumosGameCrossWritesNothing) {
  const fs::path game = "/usr/share/sumo/tools/game";
  if (!fs::exists(game / "cross.sumocfg") || !fs::exists(game / "input_additional.add.xml"))
    GTEST_SKIP() << "SUMO's tools/game is not installed";
  const fs::path dir = fresh_dir("cross");
  fs::copy_file(game / "cross.sumocfg", dir / "cross.sumocfg");
  fs::copy_file(game / "input_additional.add.xml", dir / "input_additional.add.xml");
  fs::copy(game / "cross", dir / "cross", fs::copy_options::recursive);
  ASSERT_EQ(outputs_in_sumo_inputs(dir / "cross.sumocfg").size(), 3u);
  const std::vector<std::string> before = listing(dir);
  SimulationConfig c;
  c.sumocfg = dir / "cross.sumocfg";
  const TrackRecording tracks = record_tracks(c, 20, 20, 1000000);
  EXPECT_FALSE(tracks.steps.empty());
  EXPECT_EQ(listing(dir), before);
}

}  // namespace
}  // namespace pgt::sim
