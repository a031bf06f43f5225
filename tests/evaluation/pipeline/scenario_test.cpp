#include "evaluation/pipeline/scenario.h"

#include <gtest/gtest.h>

#include <fstream>

namespace pgt::eval {
namespace {

const std::filesystem::path kScenarios = std::filesystem::path(PGT_SOURCE_DIR) / "scenarios";

std::filesystem::path write_yaml(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::path(PGT_BINARY_DIR) / "test_tmp" / "scenario" / name;
  std::filesystem::create_directories(dir);
  // A real sumocfg to point at (the parser checks that it exists).
  std::filesystem::copy_file(kScenarios / "follow_leader" / "follow_leader.sumocfg", dir / "follow_leader.sumocfg",
                             std::filesystem::copy_options::overwrite_existing);
  std::ofstream(dir / "scenario.yaml") << text;
  return dir;
}

std::string error_of(const std::filesystem::path& dir) {
  try {
    load_scenario(dir);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return {};
}

TEST(Scenario, AllShippedScenariosLoad) {
  for (const char* name : {"follow_leader", "circular_static", "crossing_135", "pedestrians_passing", "urban_mixed"}) {
    const Scenario s = load_scenario(kScenarios / name);
    EXPECT_EQ(s.name, name);
    EXPECT_TRUE(std::filesystem::exists(s.sumocfg));
    EXPECT_EQ(s.ego, "ego");
    EXPECT_GE(s.frames, 150);
    EXPECT_LE(s.frames, 320);
    EXPECT_DOUBLE_EQ(s.dt, 0.05);
    EXPECT_FALSE(s.checks.empty()) << name;
    EXPECT_EQ(s.params.at("tracker.particles_per_cell"), "50");
    EXPECT_TRUE(s.speed_profiles.count("ego")) << name;
  }
  const Scenario f = load_scenario(kScenarios / "follow_leader");
  ASSERT_EQ(f.checks.size(), 2u);
  EXPECT_EQ(f.checks[0].metric, "objects.leader.speed_lag_frames");
  EXPECT_EQ(*f.checks[0].max, 10);
  EXPECT_FALSE(f.checks[0].min.has_value());
  EXPECT_GT(f.checks[0].line, 0);
  const Scenario c = load_scenario(kScenarios / "circular_static");
  ASSERT_EQ(c.static_obstacles.size(), 1u);
  EXPECT_EQ(c.static_obstacles[0].type, "pole");
  EXPECT_DOUBLE_EQ(c.static_obstacles[0].height_m, 2.5);
}

TEST(Scenario, ParsesEveryBlock) {
  const auto dir = write_yaml("full", R"(name: full
sumo: { config: follow_leader.sumocfg, ego: leader, seed: 7, speed_profiles: { leader: [[0, 1], [2, 3.5]] } }
frames: 12
dt: 0.1
sensor: ideal
camera: { width: 320, height: 240, focal_px: 300, baseline_m: 0.5, height_m: 1.5, pitch_deg: 2, cx: 160, cy: 120, max_range_m: 30 }
odometry: { speed_noise_mps: 0.1, yaw_rate_noise_dps: 0.2, speed_bias_mps: 0.3, yaw_rate_bias_dps: -0.4 }
sim: { range_of_interest_m: 50 }
static_obstacles:
  - { id: s1, type: sign, x: 1, y: 2, heading_deg: 90 }
stereo: { disparities: 64 }
evaluation: { dynamic_speed_mps: 0.5 }
checks:
  - { metric: grid.dynamic_tpr, min: 0.9, max: 1.0 }
panel_frames: [0, 11]
)");
  const Scenario s = load_scenario(dir / "scenario.yaml");
  EXPECT_EQ(s.name, "full");
  EXPECT_EQ(s.ego, "leader");
  EXPECT_EQ(s.sumo_seed, 7);
  EXPECT_EQ(s.frames, 12);
  EXPECT_DOUBLE_EQ(s.dt, 0.1);
  EXPECT_EQ(s.sensor, "ideal");
  EXPECT_EQ(s.camera.width, 320);
  EXPECT_DOUBLE_EQ(s.camera.cy, 120);
  EXPECT_DOUBLE_EQ(s.odometry.yaw_rate_bias_dps, -0.4);
  EXPECT_DOUBLE_EQ(s.range_of_interest_m, 50);
  ASSERT_EQ(s.static_obstacles.size(), 1u);
  EXPECT_DOUBLE_EQ(s.static_obstacles[0].width_m, 0.7);  // sign default
  EXPECT_EQ(s.params.at("stereo.disparities"), "64");
  EXPECT_EQ(s.params.at("evaluation.dynamic_speed_mps"), "0.5");
  EXPECT_EQ(s.panel_frames, (std::vector<int>{0, 11}));
  ASSERT_EQ(s.speed_profiles.at("leader").size(), 2u);
  EXPECT_DOUBLE_EQ(s.speed_profiles.at("leader")[1].second, 3.5);

  const sim::SimulationConfig c = simulation_config(s);
  EXPECT_DOUBLE_EQ(c.baseline_m, 0.5);
  EXPECT_NEAR(c.odometry.yaw_rate_noise_rps, 0.2 * M_PI / 180, 1e-15);
  EXPECT_NEAR(c.static_obstacles[0].heading_rad, M_PI / 2, 1e-15);
  EXPECT_EQ(c.seed, 7u);
  EXPECT_TRUE(c.validate().empty());
}

TEST(Scenario, ErrorsNameFileLineAndKey) {
  const std::string base = "sumo: { config: follow_leader.sumocfg, ego: ego }\n";
  struct Case { const char* name; std::string yaml; std::string expect; };
  const std::vector<Case> cases = {
      {"unknown_top", base + "framez: 3\n", "scenario.yaml:2: framez: unknown key"},
      {"unknown_camera", base + "camera:\n  widht: 3\n", "scenario.yaml:3: camera.widht: unknown key"},
      {"wrong_type", base + "frames: many\n", "scenario.yaml:2: frames: expected an integer"},
      {"zero_frames", base + "frames: 0\n", "scenario.yaml:2: frames: must be > 0"},
      {"negative_dt", base + "dt: -0.05\n", "scenario.yaml:2: dt: must be > 0"},
      {"zero_focal", base + "camera: { focal_px: 0 }\n", "scenario.yaml:2: camera.focal_px: must be > 0"},
      {"zero_baseline", base + "camera: { baseline_m: 0 }\n", "camera.baseline_m: must be > 0"},
      {"bad_sensor", base + "sensor: lidar\n", "sensor: expected stereo or ideal"},
      {"missing_cfg", "sumo: { config: nope.sumocfg }\n", "scenario.yaml:1: sumo.config: no such file"},
      {"no_cfg", "frames: 3\n", "sumo.config: missing"},
      {"check_bound", base + "checks:\n  - { metric: grid.dynamic_tpr }\n", "scenario.yaml:3: checks: 'grid.dynamic_tpr' needs min or max"},
      {"check_key", base + "checks:\n  - { metric: a, maximum: 1 }\n", "scenario.yaml:3: checks.maximum: unknown key"},
      {"obstacle_type", base + "static_obstacles:\n  - { id: a, type: tree, x: 0, y: 0 }\n", "static_obstacles.type: expected pole, sign or box"},
      {"profile_order", base.substr(0, base.size() - 3) + ", speed_profiles: { ego: [[1, 2], [0, 2]] } }\n",
       "sumo.speed_profiles.ego: times must increase"},
      {"malformed", base + "camera: { width: 3\n", "scenario.yaml:"},
      {"block_not_map", base + "tracker: 5\n", "scenario.yaml:2: tracker: expected a mapping"},
  };
  for (const auto& c : cases) {
    const std::string e = error_of(write_yaml(c.name, c.yaml));
    EXPECT_NE(e.find(c.expect), std::string::npos) << c.name << ": " << e;
  }
  EXPECT_NE(error_of(kScenarios / "no_such_scenario").find("no_such_scenario/scenario.yaml: no such file"),
            std::string::npos);
}

TEST(Scenario, Overrides) {
  Scenario s = load_scenario(kScenarios / "follow_leader");
  apply_override(s, "tracker.particles_per_cell", "25");
  EXPECT_EQ(s.params.at("tracker.particles_per_cell"), "25");
  apply_override(s, "camera.focal_px", "800");
  EXPECT_DOUBLE_EQ(s.camera.focal_px, 800);
  apply_override(s, "frames", "10");
  EXPECT_EQ(s.frames, 10);
  EXPECT_THROW(apply_override(s, "camera.fokal", "1"), ScenarioError);
  EXPECT_THROW(apply_override(s, "camera.focal_px", "-1"), ScenarioError);
  EXPECT_THROW(apply_override(s, "frames", "1.5"), ScenarioError);
  EXPECT_THROW(apply_override(s, "tracker", "1"), ScenarioError);
  try {
    apply_override(s, "odometry.speed_noise_mps", "x");
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("--set odometry.speed_noise_mps"), std::string::npos);
  }
}

TEST(Scenario, FromSumocfg) {
  const auto cfg = kScenarios / "crossing_135" / "crossing_135.sumocfg";
  const Scenario s = scenario_from_sumocfg(cfg, "crosser");
  EXPECT_EQ(s.name, "crossing_135");
  EXPECT_EQ(s.ego, "crosser");
  EXPECT_EQ(s.frames, 400);
  EXPECT_THROW(scenario_from_sumocfg(kScenarios / "none.sumocfg", ""), ScenarioError);
}

}  // namespace
}  // namespace pgt::eval
