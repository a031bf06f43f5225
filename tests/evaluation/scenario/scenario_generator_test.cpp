#include "evaluation/scenario/scenario_generator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>

#include "tests/evaluation/test_files.h"

namespace pgt::eval {
namespace {

const std::filesystem::path kScenarios = std::filesystem::path(PGT_SOURCE_DIR) / "scenarios";
constexpr double kTan = 320.0 / 600.0;  // the default camera's half field of view: 320 px at f 600 px

Scenario generated(const std::string& generator, const std::map<std::string, std::string>& parameters = {}) {
  Scenario s;
  s.dir = "/nowhere/family";
  s.generator = generator;
  for (const auto& [name, value] : parameters) set_scenario_parameter(s, name, value);
  fill_parameter_defaults(s);
  return s;
}

TEST(GroundView, DefaultCameraAndGrid) {
  const GroundView v = ground_view(grid::GridGeometry{}, stereo::StereoCamera{});
  EXPECT_DOUBLE_EQ(v.tan_left, -kTan);
  EXPECT_DOUBLE_EQ(v.tan_right, kTan);
  EXPECT_EQ(v.x_min_m, -6.4);
  EXPECT_EQ(v.z_max_m, 40);
  EXPECT_TRUE(v.contains({0, 15}));
  EXPECT_FALSE(v.contains({3, 5}));  // outside the wedge: 3 > 5 tan
}

TEST(GroundView, TimeInViewAlongALine) {
  const GroundView v = ground_view(grid::GridGeometry{}, stereo::StereoCamera{});
  // Crossing 15 m ahead at 1 m/s: the grid's sides (the wedge is 8 m wide there).
  auto t = time_in_view(v, {0, 15}, {1, 0});
  ASSERT_TRUE(t);
  EXPECT_NEAR(t->first, -6.4, 1e-12);
  EXPECT_NEAR(t->second, 6.4, 1e-12);
  // Approaching in the adjacent lane at 2 m/s: from the grid's far end to the wedge's edge.
  t = time_in_view(v, {3.5, 15}, {0, -2});
  ASSERT_TRUE(t);
  EXPECT_NEAR(t->first, -12.5, 1e-12);
  EXPECT_NEAR(t->second, (15 - 3.5 / kTan) / 2, 1e-12);
  // Standing still: always or never.
  t = time_in_view(v, {0, 15}, {0, 0});
  ASSERT_TRUE(t);
  EXPECT_TRUE(std::isinf(t->first) && std::isinf(t->second));
  EXPECT_FALSE(time_in_view(v, {9, 15}, {0, 0}));
  EXPECT_FALSE(time_in_view(v, {0, 50}, {1, 0}));  // beyond the grid's range
}

TEST(ScenarioGenerator, AutoOffsetKeepsPathsNearTheAxisOffTheEgo) {
  const std::map<std::string, std::string> expected = {{"0", "0"},     {"45", "0"},  {"69", "0"},   {"71", "-3.5"},
                                                       {"80", "-3.5"}, {"90", "3.5"}, {"100", "3.5"}, {"135", "0"},
                                                       {"260", "-3.5"}, {"270", "3.5"}, {"280", "3.5"}, {"315", "0"}};
  for (const auto& [heading, offset] : expected) {
    const auto w = plan_generated_world(generated("straight_path", {{"heading_deg", heading}}), grid::GridGeometry{});
    ASSERT_TRUE(w) << heading;
    EXPECT_EQ(w->parameters.at("offset_m"), offset) << heading;
    EXPECT_EQ(w->parameters.at("heading_deg"), heading);
  }
  const auto given = plan_generated_world(generated("straight_path", {{"heading_deg", "90"}, {"offset_m", "-2"}}),
                                          grid::GridGeometry{});
  EXPECT_EQ(given->parameters.at("offset_m"), "-2");
}

TEST(ScenarioGenerator, StraightPathRunsWhileTheTargetIsInView) {
  // Heading 0 at 36 km/h through (0, 15): in view for x -6.4..6.4 (1.28 s), plus half its length
  // (2.25 m, 0.225 s) at each end: 1.73 s, 36 frames at 0.05 s.
  Scenario s = generated("straight_path", {{"heading_deg", "0"}, {"speed_kmh", "36"}});
  auto w = plan_generated_world(s, grid::GridGeometry{});
  ASSERT_TRUE(w);
  EXPECT_EQ(w->frames, 36);
  // Frame 0: its centre 8.65 m left of the path point, in the world 0.15 m further (the rig is
  // baseline/2 left of the ego's front bumper at (0, 0)); its road starts 60 m before.
  EXPECT_NEAR(w->vehicle("target").road.front().x(), -8.65 - 0.15 - 60, 1e-9);
  EXPECT_NEAR(w->vehicle("target").road.front().y(), 15, 1e-9);
  EXPECT_NEAR(w->vehicle("target").depart_pos_m, 62.25, 1e-12);
  EXPECT_NEAR(w->vehicle("target").speed_mps, 10, 1e-12);
  EXPECT_EQ(w->ego.speed_mps, 0);
  EXPECT_EQ(w->ego.road.front(), Eigen::Vector2d(0, -60));
  EXPECT_EQ(w->ego.depart_pos_m, 60);
  // Moving with the ego at its speed: never leaves the view; the run is capped at 20 s (+1 s each end).
  s = generated("straight_path", {{"heading_deg", "90"}, {"speed_kmh", "40"}, {"ego_speed_kmh", "40"}});
  w = plan_generated_world(s, grid::GridGeometry{});
  EXPECT_EQ(w->frames, 441);
  EXPECT_NEAR(w->ego.road.back().y(), 40 / 3.6 * 440 * 0.05 + 60, 1e-9);
}

TEST(ScenarioGenerator, PathsOutOfViewAreErrorsNamingTheParameters) {
  try {
    plan_generated_world(generated("straight_path", {{"heading_deg", "0"}, {"distance_m", "60"}}), grid::GridGeometry{});
    FAIL() << "expected a ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("/nowhere/family/scenario.yaml: param.distance_m, param.offset_m: "),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(plan_generated_world(generated("lane_change", {{"gap_m", "2"}}), grid::GridGeometry{}), ScenarioError);
}

TEST(ScenarioGenerator, LaneChangeHalfwayAtTheGap) {
  const auto w = plan_generated_world(generated("lane_change"), grid::GridGeometry{});
  ASSERT_TRUE(w);
  EXPECT_EQ(w->frames, 141);  // 1.5 s + 3 s + 2.5 s
  // Halfway (t = 3 s) the ego's front is 33.3 m north and the target's centre 15 m ahead of it,
  // halfway between the lanes: on the road's middle vertex.
  const Eigen::Vector2d mid(-1.75, 40 / 3.6 * 3 + 15);
  double best = 1e9;
  for (const auto& p : w->vehicle("target").road) best = std::min(best, (p - mid).norm());
  EXPECT_LT(best, 1e-9);
  EXPECT_EQ(w->panel_frames, (std::vector<int>{30, 60, 90}));
}

// The highway family's grid: the default's 128 columns shifted 3.2 m left (x -9.6 .. 3.2 m), as
// scenarios/highway sets it, so that the oncoming lane beyond the median is in it.
grid::GridGeometry highway_grid() {
  grid::GridGeometry g;
  g.x_min_m = -9.6;
  return g;
}

// A straight road's vehicle at frame k: its centre (world m), from where its front bumper departs.
Eigen::Vector2d centre_at(const GeneratedVehicle& v, int k, double dt = 0.05) {
  const Eigen::Vector2d dir = (v.road.back() - v.road.front()).normalized();
  return v.road.front() + (v.depart_pos_m + v.speed_mps * k * dt - 2.25) * dir;
}

TEST(ScenarioGenerator, HighwayCarsByLaneAndFrame) {
  const auto w = plan_generated_world(generated("highway"), highway_grid());
  ASSERT_TRUE(w);
  const double v_e = 100 / 3.6, v_ov = 130 / 3.6, v_on = 100 / 3.6;
  // The overtaker (8.33 m/s faster, its centre 5 m behind the ego's front at frame 0, 3.35 m left of
  // the camera) enters the wedge at z = 3.35 / (320 / 600) = 6.28 m after 11.28 / 8.33 = 1.354 s
  // and leaves the grid's far end (40 m) after 45 / 8.33 = 5.4 s; the run ends when its rear has
  // left too (+2.25 / 8.33 s): 5.67 s, 115 frames at 0.05 s.
  EXPECT_EQ(w->frames, 115);
  ASSERT_EQ(w->vehicles.size(), 3u);
  EXPECT_EQ(w->vehicles[0].id, "ahead");
  EXPECT_EQ(w->vehicles[1].id, "overtaker");
  EXPECT_EQ(w->vehicles[2].id, "oncoming");
  EXPECT_NEAR(w->ego.speed_mps, v_e, 1e-12);
  EXPECT_NEAR(w->vehicle("ahead").speed_mps, v_e, 1e-12);
  EXPECT_NEAR(w->vehicle("overtaker").speed_mps, v_ov, 1e-12);
  EXPECT_NEAR(w->vehicle("oncoming").speed_mps, v_on, 1e-12);
  for (const int k : {0, 47, 65, 88, 114}) {
    const Eigen::Vector2d ego_front(0, v_e * k * 0.05);
    // The car ahead: in the ego's lane, its rear bumper 30 m ahead of the ego's front all along.
    const Eigen::Vector2d ahead = centre_at(w->vehicle("ahead"), k) - ego_front;
    EXPECT_NEAR(ahead.x(), 0, 1e-9) << k;
    EXPECT_NEAR(ahead.y(), 32.25, 1e-9) << k;
    // The overtaker: one lane (3.5 m) to the left, 5 m behind at frame 0, gaining 8.33 m/s.
    const Eigen::Vector2d overtaker = centre_at(w->vehicle("overtaker"), k) - ego_front;
    EXPECT_NEAR(overtaker.x(), -3.5, 1e-9) << k;
    EXPECT_NEAR(overtaker.y(), -5 + (v_ov - v_e) * k * 0.05, 1e-9) << k;
    // The oncoming car: 8 m left (the overtaking lane, a 1 m median, half a lane), closing at
    // 55.6 m/s, at the grid's far end (40 m) at 3 s, so 40 + 3 * 55.6 m ahead at frame 0.
    const Eigen::Vector2d oncoming = centre_at(w->vehicle("oncoming"), k) - ego_front;
    EXPECT_NEAR(oncoming.x(), -8, 1e-9) << k;
    EXPECT_NEAR(oncoming.y(), 40 + (v_e + v_on) * (3 - k * 0.05), 1e-9) << k;
  }
  const GroundView view = ground_view(highway_grid(), stereo::StereoCamera{});
  auto seen = [&](const char* id, int k) {  // its centre in the camera's view, ego frame
    const Eigen::Vector2d c = centre_at(w->vehicle(id), k) - Eigen::Vector2d(-0.15, 100 / 3.6 * k * 0.05);
    return view.contains(c);
  };
  EXPECT_TRUE(seen("ahead", 0) && seen("ahead", 114));
  EXPECT_FALSE(seen("overtaker", 27));  // 1.35 s: entering at frame 27.08
  EXPECT_TRUE(seen("overtaker", 28));
  EXPECT_TRUE(seen("overtaker", 107));  // 5.4 s (frame 108): its centre at the far end
  EXPECT_FALSE(seen("overtaker", 109));
  // The oncoming car: z 40 at 3 s (frame 60) to the wedge's edge 7.85 / (320 / 600) = 14.72 m at
  // 3 + 25.28 / 55.6 = 3.455 s (frame 69.1): 10 frames, 60 (its centre at 40 m) to 69.
  EXPECT_FALSE(seen("oncoming", 59));
  EXPECT_TRUE(seen("oncoming", 61));
  EXPECT_TRUE(seen("oncoming", 69));
  EXPECT_FALSE(seen("oncoming", 70));
  // Panels: the overtaker a quarter (2.37 s) and three quarters (4.39 s) through its time in view,
  // the oncoming car halfway through its own (3.23 s).
  EXPECT_EQ(w->panel_frames, (std::vector<int>{47, 65, 88}));
  EXPECT_NEAR(w->ego.road.back().y(), v_e * 114 * 0.05 + 60, 1e-9);
}

TEST(ScenarioGenerator, HighwayParametersMoveTheCars) {
  // The car ahead at the ego's speed stays in view; the overtaker at 150 km/h (13.9 m/s
  // faster) from beside the ego (centre at 0) leaves at 40 / 13.9 = 2.88 s, its rear 0.162 s later;
  // the oncoming car entering at 1 s leaves at 1.455 s: 3.042 s, 62 frames.
  const auto w = plan_generated_world(generated("highway", {{"overtake_speed_kmh", "150"}, {"overtake_start_m", "0"},
                                                            {"oncoming_enter_s", "1"}, {"gap_m", "20"}}),
                                      highway_grid());
  ASSERT_TRUE(w);
  EXPECT_EQ(w->frames, 62);
  EXPECT_NEAR(centre_at(w->vehicle("ahead"), 0).y(), 22.25, 1e-9);
  EXPECT_NEAR(centre_at(w->vehicle("overtaker"), 0).y(), 0, 1e-9);
  EXPECT_NEAR(centre_at(w->vehicle("oncoming"), 20).y(), 40 + 100 / 3.6, 1e-9);  // at frame 20 (1 s): z 40
  // In the default grid (x from -6.4 m) the oncoming lane is never seen: an error naming the key.
  try {
    plan_generated_world(generated("highway"), grid::GridGeometry{});
    FAIL() << "expected a ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("param.oncoming_offset_m: "), std::string::npos) << e.what();
  }
  // An overtaker slower than the ego, starting behind it, never comes into view.
  EXPECT_THROW(plan_generated_world(generated("highway", {{"overtake_speed_kmh", "90"}}), highway_grid()), ScenarioError);
  // Standing ego and oncoming car: nothing closes in.
  EXPECT_THROW(plan_generated_world(generated("highway", {{"ego_speed_kmh", "0"}, {"oncoming_speed_kmh", "0"}}),
                                    highway_grid()),
               ScenarioError);
}

TEST(ScenarioGenerator, HighwayInputsNameEveryCarAndItsSpeed) {
  const auto dir = testing::scratch_dir("scenario_generator", "highway");
  Scenario s = generated("highway", {{"overtake_speed_kmh", "180"}});
  const auto w = plan_generated_world(s, highway_grid());
  const Scenario out = with_generated_inputs(s, *w, dir / "sumo");
  EXPECT_EQ(out.frames, w->frames);
  for (const char* id : {"ego", "ahead", "overtaker", "oncoming"}) EXPECT_TRUE(out.speed_profiles.count(id)) << id;
  EXPECT_NEAR(out.speed_profiles.at("overtaker").front().second, 50, 1e-12);
  std::ifstream routes(dir / "sumo" / "generated.rou.xml");
  const std::string text((std::istreambuf_iterator<char>(routes)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("maxSpeed=\"51\""), std::string::npos) << text;  // above the overtaker's 50 m/s
  EXPECT_NE(text.find("<vehicle id=\"oncoming\""), std::string::npos);
}

TEST(ScenarioParameters, NamesAndValuesAreChecked) {
  Scenario s = generated("straight_path");
  EXPECT_EQ(s.parameters.size(), 5u);
  EXPECT_EQ(s.parameters.at("offset_m"), "auto");
  EXPECT_THROW(set_scenario_parameter(s, "speed", "40"), std::invalid_argument);
  EXPECT_THROW(set_scenario_parameter(s, "speed_kmh", "fast"), std::invalid_argument);
  EXPECT_THROW(set_scenario_parameter(s, "speed_kmh", "151"), std::invalid_argument);
  EXPECT_THROW(set_scenario_parameter(s, "speed_kmh", "auto"), std::invalid_argument);
  EXPECT_NO_THROW(set_scenario_parameter(s, "offset_m", "auto"));
  Scenario plain;
  EXPECT_THROW(set_scenario_parameter(plain, "speed_kmh", "40"), std::invalid_argument);
}

TEST(ScenarioParameters, ShippedFamiliesLoadAndOverride) {
  for (const char* name : {"crossing", "oncoming", "cut_in"}) {
    const Scenario s = load_scenario(kScenarios / name);
    EXPECT_FALSE(s.generator.empty()) << name;
    EXPECT_TRUE(s.sumocfg.empty());
    EXPECT_EQ(s.parameters.size(), 5u) << name;
    EXPECT_FALSE(s.frames_set);
    EXPECT_FALSE(s.checks.empty());
  }
  const Scenario highway = load_scenario(kScenarios / "highway");
  EXPECT_EQ(highway.generator, "highway");
  EXPECT_EQ(highway.parameters.size(), 8u);
  EXPECT_FALSE(highway.checks.empty());
  Scenario s = load_scenario(kScenarios / "crossing");
  EXPECT_EQ(s.parameters.at("heading_deg"), "135");
  apply_override(s, Setting{"param.heading_deg", "45"});
  EXPECT_EQ(s.parameters.at("heading_deg"), "45");
  try {
    apply_override(s, Setting{"param.speed_kmh", "500"});
    FAIL() << "expected a ScenarioError";
  } catch (const ScenarioError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("--set param.speed_kmh: "), std::string::npos) << what;
    EXPECT_NE(what.find("--set param.speed_kmh: 500 is outside [0, 150] km/h"), std::string::npos) << what;
  }
  EXPECT_THROW(apply_override(s, Setting{"param.spead_kmh", "50"}), ScenarioError);
  Scenario fixed = load_scenario(kScenarios / "follow_leader");
  EXPECT_THROW(apply_override(fixed, Setting{"param.speed_kmh", "50"}), ScenarioError);
}

std::string load_error(const std::string& name, const std::string& yaml) {
  const auto dir = testing::scratch_dir("scenario_generator", name);
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "scenario.yaml") << yaml;
  try {
    load_scenario(dir);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return {};
}

TEST(ScenarioParameters, FileErrorsNameTheLineAndKey) {
  EXPECT_NE(load_error("unknown", "sumo: { generator: straight_path }\nparameters: { spead_kmh: 3 }\n")
                .find("scenario.yaml:2: parameters.spead_kmh: generator straight_path has no parameter 'spead_kmh'"),
            std::string::npos);
  EXPECT_NE(load_error("range", "parameters:\n  heading_deg: 400\nsumo: { generator: straight_path }\n")
                .find("scenario.yaml:2: parameters.heading_deg: 400 is outside [0, 360] deg"),
            std::string::npos);
  EXPECT_NE(load_error("no_generator", "sumo: { config: x.sumocfg }\nparameters: { a: 1 }\n").find(": sumo.config: "),
            std::string::npos);  // the missing file comes first
  EXPECT_NE(load_error("bad_generator", "sumo: { generator: spiral }\n").find("sumo.generator: no generator 'spiral'"),
            std::string::npos);
  EXPECT_NE(load_error("none", "frames: 10\nparameters: { a: 1 }\n").find("parameters: needs sumo.generator"),
            std::string::npos);
}

TEST(ScenarioGenerator, WritesTheInputsAndBuildsTheNet) {
  const auto dir = testing::scratch_dir("scenario_generator", "inputs");
  Scenario s = generated("straight_path", {{"heading_deg", "0"}, {"speed_kmh", "36"}});
  const auto w = plan_generated_world(s, grid::GridGeometry{});
  const Scenario out = with_generated_inputs(s, *w, dir / "sumo");
  EXPECT_EQ(out.sumocfg, dir / "sumo" / "generated.sumocfg");
  EXPECT_TRUE(std::filesystem::is_regular_file(dir / "sumo" / "generated.net.xml"));
  EXPECT_EQ(out.ego, "ego");
  EXPECT_EQ(out.frames, 36);
  EXPECT_EQ(out.parameters.at("offset_m"), "0");
  EXPECT_EQ(out.speed_profiles.at("target").front().second, 10);
  Scenario given = s;
  given.frames = 7;
  given.frames_set = true;
  EXPECT_EQ(with_generated_inputs(given, *w, dir / "sumo2").frames, 7);
}

}  // namespace
}  // namespace pgt::eval
