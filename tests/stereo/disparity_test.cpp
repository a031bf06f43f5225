#include "tracker/stereo/disparity.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "tests/stereo/test_worlds.h"

namespace pgt::stereo {
namespace {

constexpr std::int16_t kUnmatched = -16;  // SGBM's mark for min_disparity 0

// The filter's rule written out: a window holding an unmatched pixel or a span above the step.
cv::Mat brute_force_discontinuities(const cv::Mat& d16, int radius, double max_step_px) {
  cv::Mat mask(d16.size(), CV_8UC1, cv::Scalar(0));
  for (int v = 0; v < d16.rows; ++v) {
    for (int u = 0; u < d16.cols; ++u) {
      bool hole = false;
      int low = 1 << 20, high = -(1 << 20);
      for (int y = std::max(v - radius, 0); y <= std::min(v + radius, d16.rows - 1); ++y) {
        for (int x = std::max(u - radius, 0); x <= std::min(u + radius, d16.cols - 1); ++x) {
          const int d = d16.at<std::int16_t>(y, x);
          hole |= d < 0;
          low = std::min(low, d);
          high = std::max(high, d);
        }
      }
      if (hole || high - low > max_step_px * kDisparityScale) mask.at<std::uint8_t>(v, u) = 255;
    }
  }
  return mask;
}

// A step of 6 px at column 20, a road-like ramp of 0.25 px per row on both sides, and one hole.
TEST(DiscontinuityMask, DropsTheWindowAroundStepsAndHolesButNotARoadRamp) {
  cv::Mat d16(30, 40, CV_16SC1);
  for (int v = 0; v < d16.rows; ++v) {
    for (int u = 0; u < d16.cols; ++u) d16.at<std::int16_t>(v, u) = static_cast<std::int16_t>((u < 20 ? 160 : 64) + 4 * v);
  }
  d16.at<std::int16_t>(5, 5) = kUnmatched;
  const int radius = 3;
  const cv::Mat mask = discontinuity_mask(d16, radius, 2.0, 0);
  ASSERT_EQ(mask.type(), CV_8UC1);
  for (int v = 0; v < d16.rows; ++v) {
    for (int u = 0; u < d16.cols; ++u) {
      const bool across_step = u >= 20 - radius && u <= 19 + radius;
      const bool near_hole = std::abs(v - 5) <= radius && std::abs(u - 5) <= radius;
      EXPECT_EQ(mask.at<std::uint8_t>(v, u) != 0, across_step || near_hole) << v << "," << u;
    }
  }
  EXPECT_EQ(cv::countNonZero(discontinuity_mask(d16, 0, 2.0, 0)), 0) << "radius 0 disables the filter";
}

TEST(DiscontinuityMask, EqualsTheWindowRuleOnARandomDisparity) {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> patch(0, 3);
  std::uniform_int_distribution<int> jitter(-6, 6);
  cv::Mat d16(48, 64, CV_16SC1);
  for (int v = 0; v < d16.rows; ++v) {
    for (int u = 0; u < d16.cols; ++u) {
      // 8x8 patches at one of four depths, a few sub-pixel steps of noise, and 3% holes.
      const int level = patch(rng) == 0 ? 0 : 1;
      const int base = 16 * (4 + 5 * (((u / 8) * 7 + (v / 8) * 3) % 4));
      d16.at<std::int16_t>(v, u) = static_cast<std::int16_t>(
          std::uniform_int_distribution<int>(0, 99)(rng) < 3 ? kUnmatched : base + level * jitter(rng));
    }
  }
  for (int radius : {1, 2, 3}) {
    for (double step : {0.5, 2.0, 10.0}) {
      const cv::Mat fast = discontinuity_mask(d16, radius, step, 0);
      const cv::Mat plain = brute_force_discontinuities(d16, radius, step);
      EXPECT_EQ(cv::countNonZero(fast != plain), 0) << "radius " << radius << ", step " << step;
    }
  }
  EXPECT_THROW(discontinuity_mask(cv::Mat(), 3, 2.0, 0), StereoError);
}

// Share of a frame's matched pixels (on surfaces within 40 m) whose disparity misses the exact
// one of the rendered depth by more than 1 px.
double gross_error_share(const cv::Mat& d16, const testing::RenderedPair& frame, const StereoCamera& camera) {
  const double bf = camera.baseline_m * camera.focal_px;
  long matched = 0, gross = 0;
  for (int v = 0; v < d16.rows; ++v) {
    for (int u = 0; u < d16.cols; ++u) {
      const float depth = frame.depth.at<float>(v, u);
      const int d = d16.at<std::int16_t>(v, u);
      if (d < 0 || !(depth <= 40.0f)) continue;
      ++matched;
      gross += std::abs(d / kDisparityScale - bf / depth) > 1.0;
    }
  }
  return static_cast<double>(gross) / static_cast<double>(matched);
}

// The street's boxes: SGBM lends their disparity to the road and sky beside their outlines;
// the filter removes most of it (measured 1.3% of matched pixels without, 0.16% with).
TEST(DisparityMatcher, DiscontinuityFilterRemovesFatteningAtTheStreetBoxes) {
  const StereoCamera camera = testing::default_camera();
  const auto& frame = testing::street_frame();
  StereoConfig unfiltered;
  unfiltered.discontinuity_radius_px = 0;
  const double with_filter = gross_error_share(DisparityMatcher(camera, StereoConfig{}).compute(frame.left, frame.right), frame, camera);
  const double without = gross_error_share(DisparityMatcher(camera, unfiltered).compute(frame.left, frame.right), frame, camera);
  EXPECT_LT(with_filter, 0.003);
  EXPECT_GT(without, 4.0 * with_filter);
}

// SGBM matches nothing left of valid_disparity_columns().first and, on the textured road, some
// rows of every column from there to last.
TEST(DisparityMatcher, MatchesInsideTheValidColumnsOnly) {
  const StereoCamera camera = testing::default_camera();
  const StereoConfig config;
  const cv::Mat d16 = DisparityMatcher(camera, config).compute(testing::flat_road_frame().left, testing::flat_road_frame().right);
  const ValidColumns columns = valid_disparity_columns(camera, config);
  const cv::Mat matched = d16 >= 0;
  for (int u = 0; u < camera.width; ++u) {
    const int rows = cv::countNonZero(matched.col(u));
    if (u < columns.first - 1) {
      EXPECT_EQ(rows, 0) << "column " << u;
    } else if (u >= columns.first && u <= columns.last) {
      EXPECT_GT(rows, 100) << "column " << u;
    }
  }
}

}  // namespace
}  // namespace pgt::stereo
