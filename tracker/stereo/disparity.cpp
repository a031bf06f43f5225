#include "tracker/stereo/disparity.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace pgt::stereo {
namespace {

int cv_mode(SgbmMode mode) {
  switch (mode) {
    case SgbmMode::kSgbm: return cv::StereoSGBM::MODE_SGBM;
    case SgbmMode::kHh: return cv::StereoSGBM::MODE_HH;
    case SgbmMode::kSgbm3Way: return cv::StereoSGBM::MODE_SGBM_3WAY;
    case SgbmMode::kHh4: return cv::StereoSGBM::MODE_HH4;
  }
  return cv::StereoSGBM::MODE_SGBM_3WAY;
}

void check_image(const cv::Mat& image, const char* name, const StereoCamera& camera) {
  if (image.empty()) throw StereoError(std::string("stereo: the ") + name + " image is empty");
  if (image.type() != CV_8UC1) {
    throw StereoError(std::string("stereo: the ") + name + " image must be 8-bit grey (CV_8UC1), got type " +
                      std::to_string(image.type()));
  }
  if (image.cols != camera.width || image.rows != camera.height) {
    throw StereoError(std::string("stereo: the ") + name + " image is " + std::to_string(image.cols) + "x" +
                      std::to_string(image.rows) + ", the camera is " + std::to_string(camera.width) + "x" +
                      std::to_string(camera.height));
  }
}

}  // namespace

void check_stereo_pair(const cv::Mat& left, const cv::Mat& right, const StereoCamera& camera) {
  check_image(left, "left", camera);
  check_image(right, "right", camera);
}

ValidColumns valid_disparity_columns(const StereoCamera& camera, const StereoConfig& config) {
  // SGBM also leaves holes in the last column, so the filter erodes both sides.
  const int margin = config.block_size_px / 2 + config.discontinuity_radius_px;
  return {std::max(config.min_disparity_px + config.num_disparities - 1, 0) + margin, camera.width - 1 - margin};
}

namespace {

// texture_mask's mean |∂I/∂u|, compared into `mask` with `cmp` (CMP_GE: textured, CMP_LT: flat).
void compare_texture(const cv::Mat& left, double min_grey, int window_px, int cmp, cv::Mat& gradient,
                     cv::Mat& texture, cv::Mat& mask) {
  // Sobel's 3x3 x-kernel weighs the central difference by 4 (1-2-1 smoothing × ±1 over 2 px):
  // divide by 8 for grey levels per pixel.
  cv::Sobel(left, gradient, CV_16S, 1, 0, 3);
  gradient = cv::abs(gradient);
  cv::boxFilter(gradient, texture, CV_32F, cv::Size(window_px, window_px), cv::Point(-1, -1), true,
                cv::BORDER_REPLICATE);
  cv::compare(texture, 8.0 * min_grey, mask, cmp);
}

// discontinuity_mask into `mask`, with `work` and `high` as scratch.
void compare_discontinuities(const cv::Mat& disparity16, int radius_px, double max_step_px, int min_disparity_px,
                             cv::Mat& work, cv::Mat& high, cv::Mat& mask) {
  if (radius_px <= 0) {
    mask.create(disparity16.size(), CV_8UC1);
    mask.setTo(cv::Scalar(0));
    return;
  }
  // Unmatched pixels take the lowest CV_16S value: a window holding one spans (saturated) 32767,
  // more than any step, so one max and one min filter find both holes and steps.
  cv::compare(disparity16, min_disparity_px * kDisparityScale, mask, cv::CMP_LT);
  disparity16.copyTo(work);
  work.setTo(cv::Scalar(std::numeric_limits<std::int16_t>::min()), mask);
  const cv::Mat square = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * radius_px + 1, 2 * radius_px + 1));
  // The default border value of dilate/erode is neutral: outside the image nothing counts.
  cv::dilate(work, high, square);
  cv::erode(work, work, square);
  cv::subtract(high, work, high);  // saturating
  cv::compare(high, std::min(max_step_px * kDisparityScale, 32766.0), mask, cv::CMP_GT);
}

// Gradient-based sub-pixel refinement (see StereoConfig::subpixel_window_px) of the matched
// pixels of disparity16, in place, over a window along the row that stops where the whole
// disparity changes by more than one pixel (another surface) or a pixel is unmatched.
void refine_subpixel(const cv::Mat& left, const cv::Mat& right, int window_px, int min_disparity_px,
                     cv::Mat& disparity16, std::vector<double>& sums, std::vector<int> (&runs)[2]) {
  const int rows = left.rows, cols = left.cols, radius = window_px / 2;
  // CV_16S disparities carry 4 fractional bits: (value + 8) >> 4 rounds to the whole disparity.
  auto whole_px = [](std::int16_t value) { return (value + 8) >> 4; };
  const int matched_min = min_disparity_px * 16;
  constexpr float kMaxStep = 0.6f;  // px; beyond, the whole disparity itself was wrong
  // Prefix sums along the row of g (I_R(u - D) - I_L(u)) and g², g = ∂I_R/∂u at u - D.
  sums.assign(2 * static_cast<std::size_t>(cols + 1), 0.0);
  double* num = sums.data();
  double* den = num + cols + 1;
  std::vector<int>& run_start = runs[0];
  std::vector<int>& run_end = runs[1];
  run_start.resize(static_cast<std::size_t>(cols));
  run_end.resize(static_cast<std::size_t>(cols));
  for (int v = 0; v < rows; ++v) {
    std::int16_t* d = disparity16.ptr<std::int16_t>(v);
    const std::uint8_t* lv = left.ptr<std::uint8_t>(v);
    const std::uint8_t* rv = right.ptr<std::uint8_t>(v);
    for (int u = 0; u < cols; ++u) {
      const int x = u - whole_px(d[u]);
      double n = 0.0, q = 0.0;
      if (d[u] >= matched_min && x >= 1 && x < cols - 1) {
        const double g = 0.5 * (static_cast<int>(rv[x + 1]) - static_cast<int>(rv[x - 1]));
        n = g * (static_cast<int>(rv[x]) - static_cast<int>(lv[u]));
        q = g * g;
      }
      num[u + 1] = num[u] + n;
      den[u + 1] = den[u] + q;
    }
    // Runs of matched pixels whose whole disparities step by at most one pixel.
    for (int u = 0; u < cols; ++u) {
      const bool joins = u > 0 && d[u] >= matched_min && d[u - 1] >= matched_min &&
                         std::abs(whole_px(d[u]) - whole_px(d[u - 1])) <= 1;
      run_start[static_cast<std::size_t>(u)] = joins ? run_start[static_cast<std::size_t>(u - 1)] : u;
    }
    for (int u = cols - 1; u >= 0; --u) {
      const bool joins = u < cols - 1 && run_start[static_cast<std::size_t>(u + 1)] == run_start[static_cast<std::size_t>(u)];
      run_end[static_cast<std::size_t>(u)] = joins ? run_end[static_cast<std::size_t>(u + 1)] : u;
    }
    for (int u = 0; u < cols; ++u) {
      if (d[u] < matched_min) continue;
      const int a = std::max(u - radius, run_start[static_cast<std::size_t>(u)]);
      const int b = std::min(u + radius, run_end[static_cast<std::size_t>(u)]) + 1;
      const double q = den[b] - den[a];
      if (!(q > 1e-3)) continue;  // no gradient in the window: SGBM's value stays
      const double step = std::clamp((num[b] - num[a]) / q, -double{kMaxStep}, double{kMaxStep});
      const long refined = std::lround((whole_px(d[u]) + step) * 16.0);
      d[u] = static_cast<std::int16_t>(std::clamp<long>(refined, matched_min, 32767));
    }
  }
}

}  // namespace

cv::Mat texture_mask(const cv::Mat& left, double min_grey, int window_px) {
  cv::Mat gradient, texture, mask;
  compare_texture(left, min_grey, window_px, cv::CMP_GE, gradient, texture, mask);
  return mask;
}

cv::Mat discontinuity_mask(const cv::Mat& disparity16, int radius_px, double max_step_px, int min_disparity_px) {
  if (disparity16.empty() || disparity16.type() != CV_16SC1) {
    throw StereoError("stereo: the discontinuity filter needs a non-empty CV_16SC1 disparity");
  }
  cv::Mat work, high, mask;
  compare_discontinuities(disparity16, radius_px, max_step_px, min_disparity_px, work, high, mask);
  return mask;
}

DisparityMatcher::DisparityMatcher(const StereoCamera& camera, const StereoConfig& config)
    : camera_(camera), config_(config) {
  require_valid(camera, config);
  const int area = config.block_size_px * config.block_size_px;  // grey images: one channel
  sgbm_ = cv::StereoSGBM::create(config.min_disparity_px, config.num_disparities, config.block_size_px,
                                 config.p1_penalty ? config.p1_penalty : 8 * area,
                                 config.p2_penalty ? config.p2_penalty : 32 * area, config.disp12_max_diff_px,
                                 config.pre_filter_cap, config.uniqueness_ratio_pct, config.speckle_window_px,
                                 config.speckle_range_px, cv_mode(config.sgbm_mode));
}

cv::Mat DisparityMatcher::compute(const cv::Mat& left, const cv::Mat& right) {
  check_stereo_pair(left, right, camera_);
  cv::Mat disparity;
  sgbm_->compute(left, right, disparity);
  const cv::Scalar unmatched((config_.min_disparity_px - 1) * kDisparityScale);
  cv::Mat& drop = scratch_[2];
  if (config_.min_texture_grey > 0.0) {
    compare_texture(left, config_.min_texture_grey, config_.texture_window_px, cv::CMP_LT, scratch_[0], scratch_[1],
                    drop);
    disparity.setTo(unmatched, drop);
  }
  // After the texture check: pixels it removed count as holes, so that the object disparity
  // SGBM drags into a textureless region is eroded at the region's border as well.
  if (config_.discontinuity_radius_px > 0) {
    compare_discontinuities(disparity, config_.discontinuity_radius_px, config_.discontinuity_max_step_px,
                            config_.min_disparity_px, scratch_[0], scratch_[1], drop);
    disparity.setTo(unmatched, drop);
  }
  if (config_.subpixel_window_px > 0)
    refine_subpixel(left, right, config_.subpixel_window_px, config_.min_disparity_px, disparity, refine_sums_, refine_runs_);
  return disparity;
}

}  // namespace pgt::stereo
