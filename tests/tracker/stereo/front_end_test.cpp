#include "tracker/stereo/front_end.h"

#include <gtest/gtest.h>

#include "tests/tracker/stereo/test_worlds.h"
#include "tracker/stereo/camera_model.h"

namespace pgt::stereo {
namespace {

using testing::default_camera;

const FrameResult& stereo_street() {
  static const FrameResult result = [] {
    StereoFrontEnd front_end(default_camera(), StereoConfig{});
    return front_end.process_stereo(testing::street_frame().left, testing::street_frame().right);
  }();
  return result;
}

const FrameResult& ideal_street() {
  static const FrameResult result = [] {
    StereoConfig config;
    config.sensor = Sensor::kIdeal;
    StereoFrontEnd front_end(default_camera(), config);
    return front_end.process(SensorImages{{}, {}, testing::street_frame().depth});
  }();
  return result;
}

// Stereo obstacle cells of the box at 10.05 m (front face in row 100, columns 53..74) lie at
// the right place within eq. 15's σ (0.14 m = 1.4 rows at σ_d 0.25 px) and cover its face.
TEST(StereoFrontEnd, BoxAtKnownDistanceGivesCellsAtTheRightPlace) {
  const auto& result = stereo_street();
  ASSERT_TRUE(result.road.fitted);
  const grid::GridGeometry& g = result.grid.geometry;
  const double sigma_rows = depth_sigma_m(default_camera(), 10.05, 0.25) / g.cell_size_m;
  int near_face_cols = 0;
  for (int col = 54; col <= 73; ++col) {
    bool found = false;
    for (int row = 100 - static_cast<int>(std::ceil(sigma_rows)); row <= 100 + static_cast<int>(std::ceil(sigma_rows)); ++row) {
      found |= result.grid.is_occupied(row, col);
    }
    near_face_cols += found;
  }
  EXPECT_GE(near_face_cols, 18) << "of the face's 20 columns";
  // No obstacle cell between the camera and the face (rows 34..97) across its width; the two
  // columns at either silhouette are left out, where occlusion mismatches do land in front.
  for (int row = 34; row < 100 - static_cast<int>(std::ceil(2 * sigma_rows)); ++row) {
    for (int col = 55; col <= 72; ++col) EXPECT_FALSE(result.grid.is_occupied(row, col)) << row << "," << col;
  }
}

TEST(StereoFrontEnd, ReportsTimingsAndCarriesTheFieldOfView) {
  const auto& result = stereo_street();
  EXPECT_GT(result.timings.disparity_ms, 0.0);
  EXPECT_GT(result.timings.points_ms, 0.0);
  EXPECT_GT(result.timings.total_ms(), result.timings.disparity_ms);
  EXPECT_EQ(result.disparity.type(), CV_16SC1);
  EXPECT_EQ(result.grid.in_view, field_of_view(default_camera(), grid::GridGeometry{}, StereoConfig{}));
  EXPECT_EQ(result.points.size(), result.points.pixels.size());
  EXPECT_EQ(ideal_street().sensor, Sensor::kIdeal);
  EXPECT_TRUE(ideal_street().disparity.empty());
}

TEST(StereoFrontEnd, RejectsEmptyOrMismatchedImages) {
  StereoFrontEnd front_end(default_camera(), StereoConfig{});
  const auto& frame = testing::street_frame();
  auto message = [&](const cv::Mat& left, const cv::Mat& right) -> std::string {
    try {
      front_end.process_stereo(left, right);
    } catch (const StereoError& e) {
      return e.what();
    }
    return "accepted";
  };
  EXPECT_NE(message(cv::Mat(), frame.right).find("left image is empty"), std::string::npos);
  EXPECT_NE(message(frame.left, cv::Mat()).find("right image is empty"), std::string::npos);
  EXPECT_NE(message(frame.left, frame.right(cv::Rect(0, 0, 320, 240)).clone()).find("right image is 320x240"),
            std::string::npos);
  cv::Mat colour;
  cv::Mat channels[] = {frame.left, frame.left, frame.left};
  cv::merge(channels, 3, colour);
  EXPECT_NE(message(colour, frame.right).find("CV_8UC1"), std::string::npos);
  StereoConfig ideal;
  ideal.sensor = Sensor::kIdeal;
  StereoFrontEnd ideal_front_end(default_camera(), ideal);
  EXPECT_THROW(ideal_front_end.process(SensorImages{frame.left, frame.right, {}}), StereoError);
  StereoConfig bad;
  bad.num_disparities = 60;
  EXPECT_THROW(StereoFrontEnd(default_camera(), bad), StereoError);
}

}  // namespace
}  // namespace pgt::stereo
