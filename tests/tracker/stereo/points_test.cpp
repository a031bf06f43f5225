#include "tracker/stereo/points.h"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "tests/tracker/stereo/test_worlds.h"
#include "tracker/stereo/camera_model.h"
#include "tracker/stereo/disparity.h"

namespace pgt::stereo {
namespace {

using testing::default_camera;

TEST(CameraModel, PitchedOpticalAxisMeetsTheRoadWhereTrigonometrySays) {
  StereoCamera camera;
  camera.pitch_deg = 5.0;
  const double pitch = 5.0 * M_PI / 180.0;
  // The principal ray reaches y = 0 after h / sin θ along the axis, at z = h / tan θ.
  const Eigen::Vector3f p = ego_from_left_camera(camera) *
                            camera_point(camera, static_cast<float>(camera.principal_u()),
                                         static_cast<float>(camera.principal_v()), static_cast<float>(1.3 / std::sin(pitch)));
  EXPECT_NEAR(p.y(), 0.0, 1e-5);
  EXPECT_NEAR(p.z(), 1.3 / std::tan(pitch), 1e-4);
  EXPECT_NEAR(p.x(), 0.0, 1e-6);
  // Eq. 15 at 20 m with the paper's 0.25 px: σ_z = 400 · 0.25 / 180 m.
  EXPECT_NEAR(depth_sigma_m(camera, 20.0, 0.25), 100.0 / 180.0, 1e-12);
}

TEST(PointsFromDepth, ReproducesTheRayCastHitPointsWithTheirPixels) {
  const auto& frame = testing::street_frame();
  const PointCloud cloud = points_from_depth(frame.depth, default_camera(), 0.0, 1);
  ASSERT_GT(cloud.size(), 100000u);
  ASSERT_EQ(cloud.pixels.size(), cloud.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const cv::Vec3f hit = frame.hit.at<cv::Vec3f>(cloud.pixels[i].y(), cloud.pixels[i].x());
    const Eigen::Vector3f expected(hit[0], hit[1], hit[2]);
    worst = std::max(worst, static_cast<double>((cloud.positions[i] - expected).norm() / expected.z()));
    ASSERT_LE(cloud.positions[i].z(), 40.0f + 1e-3f) << "depth beyond max_range_m kept";
  }
  EXPECT_LT(worst, 1e-5) << "relative error of the worst point";
}

TEST(PointsFromDepth, DisparityNoiseIsSeededAndHasTheRequestedSigma) {
  const StereoCamera camera = default_camera();
  const cv::Mat depth(camera.height, camera.width, CV_32FC1, cv::Scalar(12.0f));
  const PointCloud a = points_from_depth(depth, camera, 0.5, 42);
  const PointCloud b = points_from_depth(depth, camera, 0.5, 42);
  const PointCloud c = points_from_depth(depth, camera, 0.5, 43);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.size(), static_cast<std::size_t>(camera.width * camera.height));
  EXPECT_TRUE(std::equal(a.positions.begin(), a.positions.end(), b.positions.begin()));
  EXPECT_FALSE(std::equal(a.positions.begin(), a.positions.end(), c.positions.begin()));
  // Recover the disparity error of every pixel from its (level camera) ego z.
  const double bf = camera.baseline_m * camera.focal_px;
  double sum = 0.0, sum_sq = 0.0;
  for (const auto& p : a.positions) {
    const double error = bf / p.z() - bf / 12.0;
    sum += error;
    sum_sq += error * error;
  }
  const double n = static_cast<double>(a.size());
  EXPECT_NEAR(sum / n, 0.0, 0.005);
  EXPECT_NEAR(std::sqrt(sum_sq / n - (sum / n) * (sum / n)), 0.5, 0.01);
}

TEST(PointsFromStereo, FlatRoadPointsLieOnThePlaneWithinSigmaZ) {
  const auto& frame = testing::flat_road_frame();
  const StereoCamera camera = default_camera();
  const StereoConfig config;
  DisparityMatcher matcher(camera, config);
  const PointCloud cloud = points_from_disparity(matcher.compute(frame.left, frame.right), camera, config);
  // Eq. 15 with σ_d = 0.35 px, SGBM 3-way's measured error on this road (the paper assumes
  // 0.25 px): its sub-pixel step locks to whole disparities (±0.5 px) and its top-down-only
  // aggregation pulls the road's disparity ~0.2 px toward the farther rows above. The point's
  // depth error is compared with the exact depth of its pixel (level rig: depth = ego z), and
  // its height with the plane y = 0.
  constexpr double kSigmaD = 0.35;
  int within_one = 0, within_three = 0, height_ok = 0, road_pixels = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const float true_depth = frame.depth.at<float>(cloud.pixels[i].y(), cloud.pixels[i].x());
    ASSERT_TRUE(std::isfinite(true_depth)) << "a point on the sky";
    const double sigma_z = depth_sigma_m(camera, true_depth, kSigmaD);
    const double error = std::abs(cloud.positions[i].z() - true_depth);
    within_one += error <= sigma_z;
    within_three += error <= 3.0 * sigma_z;
    // A depth error δ moves a road point along its ray, changing its height by δ·h/z.
    height_ok += std::abs(cloud.positions[i].y()) <= 3.0 * sigma_z * camera.height_m / true_depth + 0.005;
  }
  const ValidColumns columns = valid_disparity_columns(camera, config);
  for (int v = 0; v < camera.height; ++v) {
    for (int u = columns.first; u <= columns.last; ++u) road_pixels += frame.depth.at<float>(v, u) <= 40.0f;
  }
  const double n = static_cast<double>(cloud.size());
  EXPECT_GT(n, 0.8 * road_pixels) << "SGBM matched too little of the textured road";
  EXPECT_GT(within_one / n, 0.68);
  EXPECT_GT(within_three / n, 0.97);
  EXPECT_GT(height_ok / n, 0.97);
}

// Every kept pixel of an SGBM disparity, in row-major order, reprojected by the camera model
// (camera_point, then ego_from_left_camera) pixel by pixel: the two-pass, row-parallel
// reprojection must give the same points. A pitched rig, so that both rotation rows count.
TEST(PointsFromDisparity, EqualTheCameraModelPixelByPixel) {
  StereoCamera camera = default_camera();
  camera.pitch_deg = 2.0;
  const StereoConfig config;
  const auto& frame = testing::street_frame();
  const cv::Mat disparity = DisparityMatcher(camera, config).compute(frame.left, frame.right);
  const PointCloud cloud = points_from_disparity(disparity, camera, config);
  const double bf = camera.baseline_m * camera.focal_px;
  std::size_t k = 0;
  for (int v = 0; v < disparity.rows; ++v) {
    for (int u = 0; u < disparity.cols; ++u) {
      const double d = disparity.at<std::int16_t>(v, u) / 16.0;
      if (!(d > 0.0) || bf / d > camera.max_range_m) continue;
      ASSERT_LT(k, cloud.size());
      ASSERT_EQ(cloud.pixels[k], Eigen::Vector2i(u, v));
      const Eigen::Vector3f expected = ego_from_left_camera(camera) *
                                       camera_point(camera, static_cast<float>(u), static_cast<float>(v), static_cast<float>(bf / d));
      ASSERT_LT((cloud.positions[k] - expected).norm(), 1e-5f * expected.z()) << u << "," << v;
      ++k;
    }
  }
  EXPECT_EQ(k, cloud.size());
  EXPECT_GT(k, 100000u);
}

TEST(PointsFromDisparity, DropsUnmatchedPixelsAndFarDepths) {
  StereoCamera camera;
  camera.width = 32;
  camera.height = 16;
  cv::Mat disparity(camera.height, camera.width, CV_16SC1, cv::Scalar(-16));  // unmatched
  disparity.at<std::int16_t>(3, 5) = 16 * 9;                                  // 9 px: 20 m
  disparity.at<std::int16_t>(4, 6) = 16 * 2;                                  // 2 px: 90 m > 40 m
  const PointCloud cloud = points_from_disparity(disparity, camera, StereoConfig{});
  ASSERT_EQ(cloud.size(), 1u);
  EXPECT_EQ(cloud.pixels[0], Eigen::Vector2i(5, 3));
  EXPECT_NEAR(cloud.positions[0].z(), 20.0, 1e-4);
}

TEST(PointsFromDepth, RejectsBadDepthImages) {
  const StereoCamera camera = default_camera();
  EXPECT_THROW(points_from_depth(cv::Mat(), camera, 0.0, 1), StereoError);
  EXPECT_THROW(points_from_depth(cv::Mat(camera.height, camera.width, CV_64FC1, 1.0), camera, 0.0, 1), StereoError);
  try {
    points_from_depth(cv::Mat(100, 100, CV_32FC1, 1.0f), camera, 0.0, 1);
    FAIL() << "a depth image of the wrong size was accepted";
  } catch (const StereoError& e) {
    EXPECT_NE(std::string(e.what()).find("100x100"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pgt::stereo
