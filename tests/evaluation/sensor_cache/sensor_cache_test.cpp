// The sensor cache's key (evaluation/sensor_cache/sensor_cache.h): every input of the stages before the
// tracker moves it, nothing else does. The key function takes plain data, so each part is changed
// alone here without running the pipeline.
#include "evaluation/sensor_cache/sensor_cache.h"

#include <gtest/gtest.h>

#include <fstream>
#include <optional>
#include <set>

#include "evaluation/sensor_cache/sha256.h"
#include "tests/evaluation/test_files.h"

namespace pgt::eval {
namespace {

namespace fs = std::filesystem;
const fs::path kScenarios = fs::path(PGT_SOURCE_DIR) / "scenarios";

// follow_leader's files (with its built net) in a scratch folder of their own.
fs::path scenario_copy(const std::string& name) {
  const fs::path dir = testing::scratch_dir("sensor_cache", name);
  fs::create_directories(dir);
  for (const auto& entry : fs::directory_iterator(kScenarios / "follow_leader"))
    if (entry.is_regular_file()) fs::copy_file(entry.path(), dir / entry.path().filename());
  return dir;
}

// The run's seed defaults to the scenario's sumo.seed, as in run_scenario.
std::string key_of(const Scenario& scenario, std::optional<std::uint64_t> seed = std::nullopt) {
  const StageConfigs configs = make_stage_configs(scenario, seed.value_or(static_cast<std::uint64_t>(scenario.sumo_seed)));
  return sensor_key(sensor_key_inputs(scenario, configs));
}

std::string key_with(const std::string& key, const std::string& value) {
  Scenario s = load_scenario(kScenarios / "follow_leader");
  apply_override(s, Setting{key, value});
  return key_of(s);
}

TEST(Sha256, KnownDigests) {
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  // Two blocks; and more than one 64 KiB read.
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha256_hex(std::string(100000, 'a') + "b"),
            "3ce10647828a0c12474300948edf5cef34e42a4cde2ee5a805fd80abc8684f8b");
}

TEST(SensorKey, NamesEveryFileTheSumocfgReads) {
  const auto files = sumo_input_files(kScenarios / "follow_leader" / "follow_leader.sumocfg");
  ASSERT_EQ(files.size(), 3u);
  EXPECT_EQ(files[1].filename(), "follow_leader.net.xml");
  EXPECT_EQ(files[2].filename(), "follow_leader.rou.xml");
}

// Read as XML, as SUMO reads it: single quotes, spaces in a list and several options count; a
// commented-out option does not (a text search took it, and then failed on its missing file).
TEST(SensorKey, ReadsTheSumocfgAsXml) {
  const fs::path dir = testing::scratch_dir("sensor_cache", "xml_sumocfg");
  fs::create_directories(dir);
  std::ofstream(dir / "x.sumocfg") << "<configuration>\n  <input>\n"
                                      "    <net-file value='x.net.xml'/>\n"
                                      "    <!-- <route-files value=\"old.rou.xml\"/> -->\n"
                                      "    <route-files value=\"a.rou.xml , b.rou.xml\"/>\n"
                                      "    <additional-files value=\"/abs/p.poly.xml\"/>\n"
                                      "  </input>\n</configuration>\n";
  const std::vector<fs::path> expected = {dir / "x.sumocfg", dir / "x.net.xml", dir / "a.rou.xml", dir / "b.rou.xml",
                                          "/abs/p.poly.xml"};
  EXPECT_EQ(sumo_input_files(dir / "x.sumocfg"), expected);
}

// Files SUMO reads through another (<include href>, relative to the including file, nested; a
// cycle is listed once) are in the key: an edited include records afresh. A scenario whose includes
// cycle is refused when it is read (sim/sumo_staging.h: SUMO 1.15 itself overflows its stack on one).
TEST(SensorKey, FollowsIncludesAndTheirEdits) {
  const fs::path dir = scenario_copy("includes");
  const std::string routes = testing::read_text(dir / "follow_leader.rou.xml");
  std::ofstream(dir / "follow_leader.rou.xml") << "<routes>\n  <include href=\"more/vehicles.xml\"/>\n</routes>\n";
  fs::create_directories(dir / "more");
  std::string body = routes.substr(routes.find("<routes>") + 8);
  body = body.substr(0, body.find("</routes>"));
  std::ofstream(dir / "more" / "vehicles.xml") << "<routes>" << body << "<include href=\"types.xml\"/></routes>\n";
  std::ofstream(dir / "more" / "types.xml") << "<routes><include href=\"vehicles.xml\"/></routes>\n";  // a cycle
  const auto files = sumo_input_files(dir / "follow_leader.sumocfg");
  ASSERT_EQ(files.size(), 5u);
  EXPECT_EQ(files[3], dir / "more" / "vehicles.xml");
  EXPECT_EQ(files[4], dir / "more" / "types.xml");
  EXPECT_THROW(load_scenario(dir), ScenarioError);
  std::ofstream(dir / "more" / "types.xml") << "<routes/>\n";  // nested, no cycle
  const std::string before = key_of(load_scenario(dir));
  std::ofstream(dir / "more" / "types.xml", std::ios::app) << "<!-- edited -->\n";
  EXPECT_NE(key_of(load_scenario(dir)), before);
  EXPECT_NE(scenario_input_digest(load_scenario(dir)), scenario_input_digest(load_scenario(kScenarios / "follow_leader")));
}

TEST(SensorKey, SameInputsSameKeyWhereverTheScenarioLies) {
  const std::string base = key_of(load_scenario(kScenarios / "follow_leader"));
  EXPECT_EQ(base.size(), 64u);
  EXPECT_EQ(key_of(load_scenario(kScenarios / "follow_leader")), base);
  EXPECT_EQ(key_of(load_scenario(scenario_copy("moved"))), base);
}

TEST(SensorKey, ChangesWithTheContentsOfEveryScenarioFile) {
  const std::string base = key_of(load_scenario(kScenarios / "follow_leader"));
  for (const char* file : {"follow_leader.rou.xml", "follow_leader.net.xml", "follow_leader.sumocfg"}) {
    const fs::path dir = scenario_copy(std::string("edited_") + file);
    std::ofstream(dir / file, std::ios::app) << "\n<!-- edited -->\n";
    EXPECT_NE(key_of(load_scenario(dir)), base) << file;
  }
}

TEST(SensorKey, ChangesWithEveryInputOfThePreTrackerStages) {
  const std::string base = key_with("tracker.particles_per_cell", "50");
  const std::vector<std::pair<std::string, std::string>> changes = {
      {"camera.focal_px", "610"},          {"camera.baseline_m", "0.31"},        {"camera.pitch_deg", "1"},
      {"camera.max_range_m", "35"},        {"odometry.speed_noise_mps", "0.1"},  {"odometry.yaw_rate_bias_dps", "0.5"},
      {"stereo.block_size_px", "7"},       {"stereo.min_density_ratio", "0.2"},  {"stereo.road_ransac_seed", "9"},
      {"sensor", "ideal"},                 {"dt", "0.04"},                       {"sim.range_of_interest_m", "60"},
      {"sumo.seed", "2"},                  {"tracker.grid.rows", "300"},         {"tracker.grid.cell_size_m", "0.2"},
  };
  std::set<std::string> keys = {base};
  for (const auto& [key, value] : changes) {
    const std::string changed = key_with(key, value);
    EXPECT_NE(changed, base) << key;
    keys.insert(changed);
  }
  EXPECT_EQ(keys.size(), changes.size() + 1);  // and no two changes collide

  // The world seed (--seed), given to make_stage_configs.
  const Scenario s = load_scenario(kScenarios / "follow_leader");
  EXPECT_NE(key_of(s, 2), key_of(s, 1));

  // The build of those stages (injected as data).
  SensorKeyInputs inputs = sensor_key_inputs(s, make_stage_configs(s, 1));
  const std::string built = sensor_key(inputs);
  EXPECT_EQ(inputs.build, stage_build());
  inputs.build = "another build of sim/, render/, tracker/stereo/";
  EXPECT_NE(sensor_key(inputs), built);
}

TEST(SensorKey, ChangesWithEveryCameraFaultAndTheOdometryScale) {
  // Every key of the fault table (so a fault added there is covered), at a value off its default.
  const std::string base = key_with("tracker.particles_per_cell", "50");
  std::set<std::string> keys = {base};
  std::size_t changed = 0;
  for (const auto& p : camera_fault_parameters().parameters()) {
    CameraFaults faults;
    const std::string value = p.key == "camera.right_gain" ? "1.05"
                              : p.key == "camera.body_pitch_frequency_hz" ? "2"
                              : p.key == "camera.body_pitch_damping_ratio" ? "0.8"
                                                                           : "0.5";
    ASSERT_FALSE(p.set(faults, value)) << p.key;
    ASSERT_NE(p.get(faults), p.get(CameraFaults{})) << p.key;
    const std::string key = key_with(p.key, value);
    EXPECT_NE(key, base) << p.key;
    keys.insert(key);
    ++changed;
  }
  EXPECT_EQ(changed, 12u);
  EXPECT_NE(key_with("odometry.speed_scale_error_pct", "1"), base);
  keys.insert(key_with("odometry.speed_scale_error_pct", "1"));
  EXPECT_EQ(keys.size(), changed + 2);  // no two collide

  // The defaults are the scenario's as loaded: setting one to its default keeps the key.
  EXPECT_EQ(key_with("camera.read_noise_grey", "0"), base);
  // The rig carries the right camera's rotation to the renderer.
  Scenario s = load_scenario(kScenarios / "follow_leader");
  apply_override(s, Setting{"camera.right_roll_error_deg", "0.3"});
  EXPECT_DOUBLE_EQ(make_stage_configs(s, 1).rig.right_rotation.roll_deg, 0.3);
}

TEST(SensorKey, StaysForTrackerOnlyChanges) {
  const std::string base = key_with("tracker.particles_per_cell", "50");
  for (const auto& [key, value] : std::vector<std::pair<std::string, std::string>>{
           {"tracker.particles_per_cell", "25"}, {"tracker.seed", "7"},
           {"tracker.model", "seed"}, {"reconstruction.use_motion", "false"},
           {"evaluation.measurement_every", "3"}, {"frames", "100"}}) {
    EXPECT_EQ(key_with(key, value), base) << key;
  }
  // tracker.seed moves the tracker's generator alone; the world keeps the run's seed.
  Scenario s = load_scenario(kScenarios / "follow_leader");
  apply_override(s, Setting{"tracker.seed", "7"});
  const StageConfigs c = make_stage_configs(s, 1);
  EXPECT_EQ(c.tracker.seed, 7u);
  EXPECT_EQ(c.seed, 1u);
  EXPECT_EQ(c.simulation.seed, 1u);
}

// A generated world (scenarios/crossing) is keyed by its generator and resolved parameters, not by
// the files it writes (netconvert dates them): the same parameters replay, another value records.
TEST(SensorKey, AGeneratedWorldIsItsGeneratorAndParameters) {
  auto key = [](const std::string& speed) {
    Scenario s = load_scenario(kScenarios / "crossing");
    apply_override(s, Setting{"param.speed_kmh", speed});
    return key_of(s);
  };
  EXPECT_EQ(key("40"), key("40"));
  EXPECT_NE(key("40"), key("30"));
}

}  // namespace
}  // namespace pgt::eval
