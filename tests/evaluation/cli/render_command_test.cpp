// pgt render on a real scenario (SUMO + OSMesa): the four images with their types and sizes,
// and bad input that exits 2 leaving nothing behind. Plus the sim -> render conversions.
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "evaluation/cli/commands.h"
#include "evaluation/pipeline/world_conversion.h"

namespace pgt::eval {
namespace {
namespace fs = std::filesystem;

const fs::path kScenarios = fs::path(PGT_SOURCE_DIR) / "scenarios";

class RenderCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / (std::string("pgt_render_test_") + info->name());
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(RenderCommandTest, WritesTheFourImages) {
  const fs::path out = dir_ / "frame5";
  ASSERT_EQ(pgt_main({"render", (kScenarios / "follow_leader").string(), "--frame", "5", "--out", out.string()}), 0);
  const cv::Mat left = cv::imread((out / "left.png").string(), cv::IMREAD_UNCHANGED);
  const cv::Mat right = cv::imread((out / "right.png").string(), cv::IMREAD_UNCHANGED);
  const cv::Mat depth = cv::imread((out / "depth.tiff").string(), cv::IMREAD_UNCHANGED);
  const cv::Mat ids = cv::imread((out / "ids.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(left.type(), CV_8UC1);
  ASSERT_EQ(right.type(), CV_8UC1);
  ASSERT_EQ(depth.type(), CV_32FC1);
  ASSERT_EQ(ids.type(), CV_16UC1);
  for (const cv::Mat* m : {&left, &right, &depth, &ids}) EXPECT_EQ(m->size(), cv::Size(640, 480));
  // The pair differs (baseline) but both are textured images, not blank.
  EXPECT_GT(cv::norm(left, right, cv::NORM_L1), 0.0);
  cv::Scalar mean, stddev;
  cv::meanStdDev(left, mean, stddev);
  EXPECT_GT(stddev[0], 5.0);
  // Level camera 1.3 m up: the road in the bottom row is ~1.3 * 600 / 240 = 3.3 m ahead.
  const float near_road = depth.at<float>(479, 320);
  EXPECT_GT(near_road, 3.0f);
  EXPECT_LT(near_road, 3.6f);
  EXPECT_TRUE(std::isinf(depth.at<float>(0, 320)));  // sky at the top centre
  // The leader 12 m ahead straddles the image centre: its key is in the id image there,
  // and its depth is about 12 m (plus the ego's front-bumper offset).
  const std::uint16_t leader = ids.at<std::uint16_t>(250, 320);
  EXPECT_GT(leader, 0);
  EXPECT_GT(depth.at<float>(250, 320), 8.0f);
  EXPECT_LT(depth.at<float>(250, 320), 20.0f);
  EXPECT_EQ(ids.at<std::uint16_t>(479, 320), 0);  // road
  // Nothing temporary remains.
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(out)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"depth.tiff", "ids.png", "left.png", "right.png"}));
}

TEST_F(RenderCommandTest, FrameBeyondTheScenarioExits2AndWritesNothing) {
  const fs::path out = dir_ / "late";
  testing::internal::CaptureStderr();
  EXPECT_EQ(pgt_main({"render", (kScenarios / "follow_leader").string(), "--frame", "320", "--out", out.string()}), 2);
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(err.rfind("pgt render: error: --frame 320 is beyond the scenario's 320 frames", 0), 0u) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(RenderCommandTest, BadInputExits2) {
  const std::string scenario = (kScenarios / "follow_leader").string();
  const fs::path out = dir_ / "bad";
  testing::internal::CaptureStderr();
  EXPECT_EQ(pgt_main({"render", scenario, "--out", out.string()}), 2);  // no --frame
  EXPECT_EQ(pgt_main({"render", scenario, "--frame", "-1", "--out", out.string()}), 2);
  EXPECT_EQ(pgt_main({"render", scenario, "--frame", "x", "--out", out.string()}), 2);
  EXPECT_EQ(pgt_main({"render", scenario, "--frame", "5"}), 2);  // no --out
  EXPECT_EQ(pgt_main({"render", (dir_ / "no_such_scenario").string(), "--frame", "5", "--out", out.string()}), 2);
  EXPECT_EQ(pgt_main({"render", scenario, "--frame", "5", "--set", "camera.focal_px=-1", "--out", out.string()}), 2);
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("pgt render: error: --frame N is required"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(RenderCommandTest, UnwritableOutputExits2) {
  fs::create_directories(dir_);
  std::ofstream(dir_ / "a_file") << "x";
  testing::internal::CaptureStderr();
  EXPECT_EQ(pgt_main({"render", (kScenarios / "follow_leader").string(), "--frame", "0", "--out",
                            (dir_ / "a_file" / "sub").string()}),
            2);
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("cannot create the output directory"), std::string::npos) << err;
}

// The test configuration's scenery (tests/data/scenery): the building's key is in ids.png.
TEST_F(RenderCommandTest, SceneryOfABareSumocfgIsInTheIdImage) {
  const fs::path config = fs::path(PGT_BINARY_DIR) / "test_data" / "scenery" / "scenery.sumocfg";
  const fs::path out = dir_ / "scenery";
  ASSERT_EQ(pgt_main({"render", "--sumocfg", config.string(), "--ego", "ego", "--frame", "0", "--out", out.string()}), 0);
  const cv::Mat ids = cv::imread((out / "ids.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(ids.type(), CV_16UC1);
  // The house (key 1, the first polygon by id) fills the wall's projection around u 420, v 200.
  EXPECT_EQ(ids.at<std::uint16_t>(200, 420), 1);
}

// A bad height in an additional file: exit 2, one line naming the file, line and key, no output.
TEST_F(RenderCommandTest, BadSceneryHeightExits2NamingFileLineAndKey) {
  const fs::path data = fs::path(PGT_BINARY_DIR) / "test_data" / "scenery";
  fs::create_directories(dir_);
  std::ofstream(dir_ / "bad.poly.xml") << "<additional>\n  <poly id=\"b\" type=\"building\" height=\"tall\" "
                                          "shape=\"60,-8 72,-8 72,-20\"/>\n</additional>\n";
  std::ofstream(dir_ / "bad.sumocfg") << "<configuration><input><net-file value=\"" << (data / "scenery.net.xml").string()
                                      << "\"/><route-files value=\"" << (data / "scenery.rou.xml").string()
                                      << "\"/><additional-files value=\"bad.poly.xml\"/></input>"
                                         "<time><end value=\"5\"/></time></configuration>\n";
  const fs::path out = dir_ / "bad_out";
  testing::internal::CaptureStderr();
  EXPECT_EQ(pgt_main({"render", "--sumocfg", (dir_ / "bad.sumocfg").string(), "--ego", "ego", "--frames", "10", "--frame", "0", "--out",
                      out.string()}),
            2);
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(err, "pgt render: error: " + (dir_ / "bad.poly.xml").string() +
                     ":2: <poly id=\"b\">: height 'tall' is not a number > 0 (metres)\n");
  EXPECT_FALSE(fs::exists(out));
}

TEST(WorldConversion, ActorShapesAndPoses) {
  std::vector<sim::Actor> actors(5);
  const sim::ActorType types[] = {sim::ActorType::kVehicle, sim::ActorType::kPedestrian, sim::ActorType::kParkedVehicle,
                                  sim::ActorType::kStaticObstacle, sim::ActorType::kStaticObstacle};
  const char* subtypes[] = {"car", "ped", "car", "sign", "box"};
  for (int k = 0; k < 5; ++k) {
    actors[k].id = "a" + std::to_string(k);
    actors[k].key = k + 1;
    actors[k].type = types[k];
    actors[k].subtype = subtypes[k];
    actors[k].centre_world = Eigen::Vector2d(10.0 + k, -2.0 * k);
    actors[k].heading_world_rad = 0.1 * k;
    actors[k].length_m = 4.0 + k, actors[k].width_m = 1.5, actors[k].height_m = 1.0 + 0.1 * k;
  }
  const auto boxes = to_render_actors(actors);
  ASSERT_EQ(boxes.size(), 5u);
  const render::ActorShape shapes[] = {render::ActorShape::kVehicle, render::ActorShape::kPedestrian,
                                       render::ActorShape::kVehicle, render::ActorShape::kPole,
                                       render::ActorShape::kBox};
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(boxes[k].id, static_cast<std::uint32_t>(k + 1));
    EXPECT_EQ(boxes[k].shape, shapes[k]) << k;
    EXPECT_DOUBLE_EQ(boxes[k].x, 10.0 + k);
    EXPECT_DOUBLE_EQ(boxes[k].y, -2.0 * k);
    EXPECT_DOUBLE_EQ(boxes[k].heading_rad, 0.1 * k);
    EXPECT_DOUBLE_EQ(boxes[k].length_m, 4.0 + k);
    EXPECT_DOUBLE_EQ(boxes[k].height_m, 1.0 + 0.1 * k);
  }
  actors[0].key = 0;
  EXPECT_THROW(to_render_actors(actors), std::invalid_argument);
}

TEST(WorldConversion, RoadAndCamera) {
  sim::RoadGeometry road;
  road.lanes.push_back({"e_0", {Eigen::Vector2d(0, 0), Eigen::Vector2d(100, 0)}, 3.2, false});
  road.lanes.push_back({"e_1", {Eigen::Vector2d(0, 3), Eigen::Vector2d(100, 3)}, 2.0, true});
  road.junctions.push_back({Eigen::Vector2d(100, -2), Eigen::Vector2d(105, -2), Eigen::Vector2d(105, 5)});
  road.bounds = Eigen::AlignedBox2d(Eigen::Vector2d(0, -2), Eigen::Vector2d(105, 5));
  const render::World world = to_render_world(road);
  ASSERT_EQ(world.lanes.size(), 2u);
  EXPECT_EQ(world.lanes[1].centreline, road.lanes[1].centreline);
  EXPECT_DOUBLE_EQ(world.lanes[1].width_m, 2.0);
  EXPECT_TRUE(world.lanes[1].is_sidewalk);
  EXPECT_FALSE(world.lanes[0].is_sidewalk);
  EXPECT_EQ(world.junctions, road.junctions);
  EXPECT_TRUE(world.bounds.isApprox(road.bounds));

  stereo::StereoCamera spec;
  spec.width = 800, spec.focal_px = 700, spec.pitch_deg = 2, spec.cx = 400.5;
  const render::CameraRig rig = to_camera_rig(spec);
  EXPECT_EQ(rig.width, 800);
  EXPECT_DOUBLE_EQ(rig.focal_px, 700);
  EXPECT_DOUBLE_EQ(rig.pitch_deg, 2);
  EXPECT_DOUBLE_EQ(rig.principal_u(), 400.5);
  EXPECT_DOUBLE_EQ(rig.principal_v(), 0.5 * (480 - 1));  // cy unset: the centre
  EXPECT_FALSE(render::validate(rig).has_value());
}

}  // namespace
}  // namespace pgt::eval
