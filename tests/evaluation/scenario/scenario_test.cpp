#include "evaluation/scenario/scenario.h"

#include <gtest/gtest.h>

#include <fstream>
#include <optional>
#include <set>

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

// The value a setting of `key` was last given, or "" when none.
std::string setting(const Scenario& s, const std::string& key) {
  std::string value;
  for (const auto& entry : s.settings)
    if (entry.key == key) value = entry.value;
  return value;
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
    EXPECT_EQ(setting(s, "tracker.particles_per_cell"), "50");
    EXPECT_TRUE(s.speed_profiles.count("ego")) << name;
  }
  const Scenario f = load_scenario(kScenarios / "follow_leader");
  ASSERT_EQ(f.checks.size(), 5u);  // the grid's two, the object track's three
  EXPECT_EQ(f.checks[0].metric, "objects.leader.speed_lag_frames");
  EXPECT_EQ(f.checks[1].metric, "objects.leader.speed_mae_kmh");
  EXPECT_TRUE(f.checks[1].expect_fail.has_value());
  EXPECT_EQ(f.checks[2].metric, "objects.leader.track.speed_mae_kmh");
  EXPECT_FALSE(f.checks[2].expect_fail.has_value());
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
stereo: { num_disparities: 64 }
evaluation: { dynamic_speed_mps: 0.5 }
checks:
  - { metric: grid.dynamic_tpr, min: 0.9, max: 1.0 }
panel_frames: [0, 11]
)");
  const Scenario s = load_scenario(dir / "scenario.yaml");
  EXPECT_EQ(s.name, "full");
  EXPECT_EQ(s.ego, "leader");
  EXPECT_EQ(s.sumo_seed, 7u);
  EXPECT_EQ(s.frames, 12);
  EXPECT_DOUBLE_EQ(s.dt, 0.1);
  EXPECT_EQ(s.sensor, "ideal");
  EXPECT_EQ(s.camera.width, 320);
  EXPECT_EQ(s.camera.cy, std::optional<double>(120));
  EXPECT_DOUBLE_EQ(s.odometry.yaw_rate_bias_dps, -0.4);
  EXPECT_DOUBLE_EQ(s.range_of_interest_m, 50);
  ASSERT_EQ(s.static_obstacles.size(), 1u);
  EXPECT_DOUBLE_EQ(s.static_obstacles[0].width_m, 0.7);  // sign default
  EXPECT_EQ(setting(s, "stereo.num_disparities"), "64");
  EXPECT_EQ(setting(s, "evaluation.dynamic_speed_mps"), "0.5");
  EXPECT_EQ(s.panel_frames, (std::vector<int>{0, 11}));
  ASSERT_EQ(s.speed_profiles.at("leader").size(), 2u);
  EXPECT_DOUBLE_EQ(s.speed_profiles.at("leader")[1].second, 3.5);

  const sim::SimulationConfig c = simulation_config(s);
  EXPECT_DOUBLE_EQ(c.baseline_m, 0.5);
  EXPECT_NEAR(c.odometry.yaw_rate_noise_rps, 0.2 * M_PI / 180, 1e-15);
  EXPECT_NEAR(c.static_obstacles[0].heading_rad, M_PI / 2, 1e-15);
  EXPECT_EQ(c.seed, 7u);
  EXPECT_FALSE(sim::validate(c).has_value());
}

TEST(Scenario, CameraFaultsAreCameraKeysOffByDefault) {
  // The fault keys sit in the camera block beside the camera's own; each lands in its struct, the
  // odometry scale error in SI for the simulation.
  const auto dir = write_yaml("faults", R"(sumo: { config: follow_leader.sumocfg, ego: ego }
camera: { focal_px: 610, read_noise_grey: 2.5, shot_noise_e_per_grey: 8, blur_sigma_px: 0.7, vignetting: 0.4,
          right_gain: 1.1, right_offset_grey: -3, right_pitch_error_deg: 0.2, right_yaw_error_deg: -0.1,
          right_roll_error_deg: 0.3, body_pitch_gain_deg_per_mps2: 0.25, body_pitch_frequency_hz: 1.2,
          body_pitch_damping_ratio: 0.35 }
odometry: { speed_scale_error_pct: 2.5 }
)");
  const Scenario s = load_scenario(dir / "scenario.yaml");
  EXPECT_DOUBLE_EQ(s.camera.focal_px, 610);
  EXPECT_DOUBLE_EQ(s.faults.image.read_noise_grey, 2.5);
  EXPECT_DOUBLE_EQ(s.faults.image.shot_noise_e_per_grey, 8);
  EXPECT_DOUBLE_EQ(s.faults.image.blur_sigma_px, 0.7);
  EXPECT_DOUBLE_EQ(s.faults.image.vignetting, 0.4);
  EXPECT_DOUBLE_EQ(s.faults.image.right_gain, 1.1);
  EXPECT_DOUBLE_EQ(s.faults.image.right_offset_grey, -3);
  EXPECT_DOUBLE_EQ(s.faults.right_rotation.pitch_deg, 0.2);
  EXPECT_DOUBLE_EQ(s.faults.right_rotation.yaw_deg, -0.1);
  EXPECT_DOUBLE_EQ(s.faults.right_rotation.roll_deg, 0.3);
  EXPECT_DOUBLE_EQ(s.faults.body_pitch.gain_deg_per_mps2, 0.25);
  EXPECT_DOUBLE_EQ(s.faults.body_pitch.natural_frequency_hz, 1.2);
  EXPECT_DOUBLE_EQ(s.faults.body_pitch.damping_ratio, 0.35);
  EXPECT_DOUBLE_EQ(simulation_config(s).odometry.speed_scale_error, 0.025);

  const Scenario plain = load_scenario(kScenarios / "follow_leader");
  EXPECT_FALSE(plain.faults.image.any());
  EXPECT_FALSE(plain.faults.right_rotation.any());
  EXPECT_EQ(plain.faults.body_pitch.gain_deg_per_mps2, 0.0);
  EXPECT_EQ(plain.odometry.speed_scale_error_pct, 0.0);

  // Out of range: the key and its rule, from the scenario file or --set.
  Scenario t = plain;
  try {
    apply_override(t, Setting{"camera.read_noise_grey", "100"});
    FAIL() << "accepted";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()), "--set camera.read_noise_grey: must be in [0, 64], got 100");
  }
  EXPECT_THROW(apply_override(t, Setting{"camera.vignetting", "-0.1"}), ScenarioError);
  EXPECT_THROW(apply_override(t, Setting{"camera.right_pitch_error_deg", "6"}), ScenarioError);
  EXPECT_THROW(apply_override(t, Setting{"camera.body_pitch_damping_ratio", "0"}), ScenarioError);
  EXPECT_THROW(apply_override(t, Setting{"odometry.speed_scale_error_pct", "-60"}), ScenarioError);
  EXPECT_FALSE(t.faults.image.any());  // refused values leave the scenario alone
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
      // Keys of the stages' blocks are checked against their tables at load, with their line.
      {"tracker_key", base + "tracker:\n  particles_per_cell: 50\n  particles_per_cel: 5\n",
       "scenario.yaml:4: tracker.particles_per_cel: unknown key"},
      {"tracker_value", base + "tracker: { seed: -1 }\n", "scenario.yaml:2: tracker.seed: must not be negative"},
      {"stereo_value", base + "\nstereo:\n  sgbm_mode: fast\n", "scenario.yaml:4: stereo.sgbm_mode: expected sgbm, hh, 3way or hh4"},
      {"evaluation_value", base + "evaluation: { video_every: -2 }\n", "scenario.yaml:2: evaluation.video_every: must be >= 0"},
      {"seed_overflow", "sumo: { config: follow_leader.sumocfg, seed: 18446744073709551616 }\n",
       "scenario.yaml:1: sumo.seed: '18446744073709551616' does not fit an unsigned 64-bit integer"},
      // yaml-cpp keeps both entries of a repeated key: refused, naming the second line.
      {"duplicate_top", base + "frames: 3\nframes: 4\n", "scenario.yaml:3: frames: given twice (first on line 2)"},
      {"duplicate_block", base + "tracker:\n  seed: 3\n  seed: 4\n", "scenario.yaml:4: tracker.seed: given twice (first on line 3)"},
      {"duplicate_flow", base + "camera: { width: 640, width: 320 }\n", "scenario.yaml:2: camera.width: given twice"},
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
  apply_override(s, {"tracker.particles_per_cell", "25"});
  EXPECT_EQ(setting(s, "tracker.particles_per_cell"), "25");
  apply_override(s, {"camera.focal_px", "800"});
  EXPECT_DOUBLE_EQ(s.camera.focal_px, 800);
  apply_override(s, {"frames", "10"});
  EXPECT_EQ(s.frames, 10);
  apply_override(s, {"sumo.seed", "1099511627776"});
  EXPECT_EQ(s.sumo_seed, 1099511627776ull);
  EXPECT_THROW(apply_override(s, {"camera.fokal", "1"}), ScenarioError);
  EXPECT_THROW(apply_override(s, {"camera.focal_px", "-1"}), ScenarioError);
  EXPECT_THROW(apply_override(s, {"frames", "1.5"}), ScenarioError);
  EXPECT_THROW(apply_override(s, {"tracker", "1"}), ScenarioError);
  EXPECT_THROW(apply_override(s, {"tracker.nonsense", "1"}), ScenarioError);
  auto message = [&](const Setting& setting) {
    try {
      apply_override(s, setting);
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message({"odometry.speed_noise_mps", "x"}), "--set odometry.speed_noise_mps: expected a number, got 'x'");
  EXPECT_EQ(message({"tracker.seed", "-1"}),
            "--set tracker.seed: must not be negative (an unsigned 64-bit integer), got '-1'");
  EXPECT_EQ(message({"tracker.seed", "-1", "best.yaml", 7}),
            "best.yaml:7: tracker.seed: must not be negative (an unsigned 64-bit integer), got '-1'");
  EXPECT_EQ(message({"stereo.nonsense", "1", "--param"}), "--param stereo.nonsense: unknown key");
}

TEST(Scenario, SettingsKeepTheirOrder) {
  const auto dir = write_yaml("order", R"(sumo: { config: follow_leader.sumocfg }
tracker: { seed: 3, particles_per_cell: 20 }
parameters: { speed_kmh: 30 }
stereo: { sensor: ideal }
tracker: { }
)");
  // (an empty second tracker: block is a repeated key as well)
  EXPECT_NE(error_of(dir).find("scenario.yaml:5: tracker: given twice"), std::string::npos) << error_of(dir);
  const auto ok = write_yaml("order_ok", R"(sumo: { config: follow_leader.sumocfg }
tracker: { seed: 3, particles_per_cell: 20 }
stereo: { sensor: ideal }
)");
  Scenario s = load_scenario(ok);
  apply_override(s, {"tracker.seed", "9"});
  // Every setting is recorded with where it came from, in order (sumo.config first, line 1) ...
  ASSERT_EQ(s.settings.size(), 5u);
  EXPECT_EQ(s.settings[0].key, "sumo.config");
  EXPECT_EQ(s.settings[1].key, "tracker.seed");
  EXPECT_EQ(s.settings[1].line, 2);
  EXPECT_EQ(s.settings[2].key, "tracker.particles_per_cell");
  EXPECT_EQ(s.settings[3].key, "stereo.sensor");
  EXPECT_EQ(s.settings[3].line, 3);
  EXPECT_EQ(s.settings[4].value, "9");
  EXPECT_EQ(s.settings[4].origin, "--set");
  EXPECT_EQ(s.setting_of("tracker.seed"), &s.settings[4]);
  // ... and each value went straight into its stage's config, the later one winning.
  EXPECT_EQ(s.tracker.seed, 9u);
  EXPECT_EQ(s.tracker.particles_per_cell, 20);
  EXPECT_EQ(s.stereo.sensor, stereo::Sensor::kIdeal);
  // A parameters: block belongs to a generated scenario (scenario_generator_test.cpp).
  const auto stray = write_yaml("stray_parameters", "sumo: { config: follow_leader.sumocfg }\nparameters: { speed_kmh: 30 }\n");
  EXPECT_NE(error_of(stray).find("parameters: needs sumo.generator"), std::string::npos) << error_of(stray);
}

TEST(Scenario, ParamsFileIsReadInOrderWithLines) {
  const auto dir = std::filesystem::path(PGT_BINARY_DIR) / "test_tmp" / "scenario" / "params_file";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "best.yaml") << "# a tuner's best point\n"
                                       "tracker.particles_per_cell: 25\n"
                                       "stereo: { sensor: ideal }\n"
                                       "tracker.seed: 4\n"
                                       "camera:\n"
                                       "  focal_px: 650\n";
  const auto settings = read_params_file(dir / "best.yaml");
  ASSERT_EQ(settings.size(), 4u);
  EXPECT_EQ(settings[0].key, "tracker.particles_per_cell");
  EXPECT_EQ(settings[0].line, 2);
  EXPECT_EQ(settings[1].key, "stereo.sensor");
  EXPECT_EQ(settings[1].line, 3);
  EXPECT_EQ(settings[2].key, "tracker.seed");
  EXPECT_EQ(settings[3].key, "camera.focal_px");
  EXPECT_EQ(settings[3].line, 6);
  EXPECT_EQ(settings[3].origin, (dir / "best.yaml").string());

  auto error = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    try {
      Scenario s = load_scenario(kScenarios / "follow_leader");
      for (const auto& setting : read_params_file(dir / name)) apply_override(s, setting);
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(error("bad_value.yaml", "frames: 10\ntracker.particles_per_cell: 0\n"),
            (dir / "bad_value.yaml").string() + ":2: tracker.particles_per_cell: must be in [1, 65535], got 0");
  EXPECT_EQ(error("bad_key.yaml", "tracker:\n  particles: 3\n"), (dir / "bad_key.yaml").string() + ":2: tracker.particles: unknown key");
  EXPECT_EQ(error("twice.yaml", "tracker.seed: 1\ntracker: { seed: 2 }\n"),
            (dir / "twice.yaml").string() + ":2: tracker.seed: given twice (first on line 1)");
  EXPECT_EQ(error("list.yaml", "tracker.seed: [1, 2]\n"), (dir / "list.yaml").string() + ":1: tracker.seed: expected a scalar value");
  EXPECT_THROW(read_params_file(dir / "no_such.yaml"), ScenarioError);
  std::ofstream(dir / "empty.yaml") << "# nothing to override\n";
  EXPECT_TRUE(read_params_file(dir / "empty.yaml").empty());
}

TEST(Scenario, EverySettableKeyIsDocumented) {
  std::set<std::string> keys;
  for (const auto& info : settable_parameters()) {
    // A scenario family's key is listed once per family that has it, its doc naming the family.
    const bool family = info.key.rfind("param.", 0) == 0;
    const std::string row = family ? info.key + " " + info.doc.substr(0, info.doc.find(':')) : info.key;
    EXPECT_TRUE(keys.insert(row).second) << row << " listed twice";
    if (family) {
      EXPECT_FALSE(info.range.empty() || info.default_value.empty()) << row;
    }
    EXPECT_FALSE(info.doc.empty()) << info.key;
    EXPECT_FALSE(info.unit.empty()) << info.key;
    EXPECT_FALSE(info.type.empty()) << info.key;
  }
  for (const char* key : {"frames", "sumo.seed", "camera.focal_px", "odometry.speed_noise_mps", "tracker.particles_per_cell",
                          "tracker.model", "stereo.sensor", "reconstruction.use_motion", "evaluation.video_every",
                          "param.heading_deg straight_path", "param.gap_m lane_change", "param.oncoming_enter_s highway"})
    EXPECT_TRUE(keys.count(key)) << key;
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
