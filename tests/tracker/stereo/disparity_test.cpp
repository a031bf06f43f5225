#include "tracker/stereo/disparity.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "tests/tracker/stereo/test_worlds.h"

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

namespace pgt::stereo {
namespace {

// Median disparity error on a textured fronto-parallel wall at depths 20-26 m (every 0.35 m):
// the mean over depths of |median|, and the largest.
struct LockError {
  double mean = 0, max = 0;
};
LockError wall_lock_error(const StereoConfig& config) {
  const StereoCamera camera = testing::default_camera();
  DisparityMatcher matcher(camera, config);
  LockError out;
  int n = 0;
  for (double z = 20.0; z < 26.0; z += 0.35) {
    testing::World world;
    world.boxes.push_back({Eigen::Vector3d(-1.5, 0.0, z), Eigen::Vector3d(1.5, 1.8, z + 2.0)});
    const auto frame = testing::render(world, camera);
    const cv::Mat d16 = matcher.compute(frame.left, frame.right);
    std::vector<double> errors;
    for (int v = 0; v < d16.rows; ++v)
      for (int u = 0; u < d16.cols; ++u) {
        const std::int16_t d = d16.at<std::int16_t>(v, u);
        if (frame.object.at<int>(v, u) != 1 || d < 0) continue;
        errors.push_back(d / kDisparityScale - camera.disparity_at_depth(frame.depth.at<float>(v, u)));
      }
    if (errors.size() < 500) continue;
    std::nth_element(errors.begin(), errors.begin() + static_cast<long>(errors.size() / 2), errors.end());
    const double median = std::abs(errors[errors.size() / 2]);
    out.mean += median;
    out.max = std::max(out.max, median);
    ++n;
  }
  EXPECT_GE(n, 15);
  out.mean /= std::max(n, 1);
  return out;
}

// SGBM alone locks to whole disparities (median error round(d) - d); the row refinement removes
// most of it.
TEST(SubpixelRefinement, RemovesThePixelLockingOfAWall) {
  const LockError sgbm = wall_lock_error(StereoConfig{});
  StereoConfig refined;
  refined.subpixel_window_px = 21;
  const LockError lk = wall_lock_error(refined);
  EXPECT_GT(sgbm.mean, 0.1) << "SGBM no longer locks: the refinement's reason is gone";
  EXPECT_LT(lk.mean, 0.03);
  EXPECT_LT(lk.max, 0.08);
  EXPECT_LT(lk.mean, 0.25 * sgbm.mean);
}

// On the flat road (disparity constant along a row) the refined depths are nearer the truth.
TEST(SubpixelRefinement, BringsRoadDepthsNearer) {
  const StereoCamera camera = testing::default_camera();
  const auto& frame = testing::flat_road_frame();
  auto within_tenth_px = [&](const StereoConfig& config) {
    const cv::Mat d16 = DisparityMatcher(camera, config).compute(frame.left, frame.right);
    int good = 0, all = 0;
    for (int v = 0; v < d16.rows; ++v)
      for (int u = 0; u < d16.cols; ++u) {
        const std::int16_t d = d16.at<std::int16_t>(v, u);
        const float depth = frame.depth.at<float>(v, u);
        if (d < 0 || !(depth <= 40.0f)) continue;
        ++all;
        good += std::abs(d / kDisparityScale - camera.disparity_at_depth(depth)) <= 0.1;
      }
    return static_cast<double>(good) / std::max(all, 1);
  };
  StereoConfig refined;
  refined.subpixel_window_px = 21;
  const double sgbm = within_tenth_px(StereoConfig{}), lk = within_tenth_px(refined);
  EXPECT_GT(lk, sgbm + 0.1) << "SGBM " << sgbm << ", refined " << lk;
}

TEST(SubpixelRefinement, RejectsAnEvenOrNegativeWindow) {
  StereoConfig config;
  config.subpixel_window_px = 4;
  EXPECT_THROW(DisparityMatcher(testing::default_camera(), config), StereoError);
  config.subpixel_window_px = -1;
  EXPECT_THROW(DisparityMatcher(testing::default_camera(), config), StereoError);
}

}  // namespace
}  // namespace pgt::stereo
