#include "tracker/stereo/road.h"

#include <gtest/gtest.h>

#include "tests/tracker/stereo/test_worlds.h"
#include "tracker/stereo/disparity.h"

namespace pgt::stereo {
namespace {

// The nominal rig (what the driver believes): 1.3 m, level. The frame was rendered from
// 1.42 m and 1.5° down, so the fit must find the true rig from the points alone.
TEST(FitRoad, RecoversTrueHeightAndPitchFromIdealPoints) {
  const StereoCamera nominal = testing::default_camera();
  const PointCloud cloud = points_from_depth(testing::pitched_frame().depth, nominal, 0.0, 1);
  const RoadPlane road = fit_road(cloud, StereoConfig{});
  ASSERT_TRUE(road.fitted);
  EXPECT_NEAR(road.camera_height_m(nominal), 1.42, 0.002);
  EXPECT_NEAR(road.camera_pitch_deg(nominal), 1.5, 0.02);
  EXPECT_LT(road.rms_m, 0.01) << "inliers include the box faces' lowest 8 cm";
}

TEST(FitRoad, RecoversTrueHeightAndPitchFromStereo) {
  const StereoCamera nominal = testing::default_camera();
  const StereoConfig config;
  DisparityMatcher matcher(nominal, config);
  const auto& frame = testing::pitched_frame();
  const PointCloud cloud = points_from_disparity(matcher.compute(frame.left, frame.right), nominal, config);
  const RoadPlane road = fit_road(cloud, config);
  ASSERT_TRUE(road.fitted);
  EXPECT_NEAR(road.camera_height_m(nominal), 1.42, 0.02);
  EXPECT_NEAR(road.camera_pitch_deg(nominal), 1.5, 0.15);
  EXPECT_GT(road.inliers, 10000);
}

TEST(FitRoad, IgnoresObstaclesAndIsRepeatable) {
  const StereoCamera camera = testing::default_camera();
  const PointCloud cloud = points_from_depth(testing::street_frame().depth, camera, 0.3, 5);
  const StereoConfig config;
  const RoadPlane a = fit_road(cloud, config);
  const RoadPlane b = fit_road(cloud, config);
  ASSERT_TRUE(a.fitted);
  EXPECT_EQ(a.normal, b.normal);
  EXPECT_EQ(a.offset_m, b.offset_m);
  EXPECT_NEAR(a.camera_height_m(camera), 1.3, 0.01);
  EXPECT_NEAR(a.camera_pitch_deg(camera), 0.0, 0.1);
}

TEST(FitRoad, FallsBackToTheNominalRoadWithoutRoadPoints) {
  PointCloud wall;  // a fronto-parallel wall at 8 m: no plane within the tilt limit
  for (int i = 0; i < 2000; ++i) {
    wall.positions.emplace_back(-2.0f + 0.002f * i, 0.5f + 0.0005f * (i % 7), 8.0f);
    wall.pixels.emplace_back(i % 640, i / 640);
  }
  const RoadPlane road = fit_road(wall, StereoConfig{});
  EXPECT_FALSE(road.fitted);
  EXPECT_EQ(road.normal, Eigen::Vector3f::UnitY());
  EXPECT_EQ(road.offset_m, 0.0f);
}

}  // namespace
}  // namespace pgt::stereo
