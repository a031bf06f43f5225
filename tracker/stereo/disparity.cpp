#include "tracker/stereo/disparity.h"

#include <algorithm>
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
  const int half_block = config.block_size_px / 2;
  return {std::max(config.min_disparity_px + config.num_disparities - 1, 0) + half_block,
          camera.width - 1 - half_block};
}

cv::Mat texture_mask(const cv::Mat& left, double min_grey, int window_px) {
  cv::Mat gradient, texture, mask;
  // Sobel's 3x3 x-kernel weighs the central difference by 4 (1-2-1 smoothing × ±1 over 2 px):
  // divide by 8 for grey levels per pixel.
  cv::Sobel(left, gradient, CV_16S, 1, 0, 3);
  gradient = cv::abs(gradient);
  cv::boxFilter(gradient, texture, CV_32F, cv::Size(window_px, window_px), cv::Point(-1, -1), true,
                cv::BORDER_REPLICATE);
  cv::compare(texture, 8.0 * min_grey, mask, cv::CMP_GE);
  return mask;
}

DisparityMatcher::DisparityMatcher(const StereoCamera& camera, const StereoConfig& config)
    : camera_(camera), config_(config) {
  validate(camera);
  validate(config);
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
  if (config_.min_texture_grey > 0.0) {
    const cv::Mat mask = texture_mask(left, config_.min_texture_grey, config_.texture_window_px);
    const auto invalid = static_cast<std::int16_t>((config_.min_disparity_px - 1) * kDisparityScale);
    disparity.setTo(cv::Scalar(invalid), mask == 0);
  }
  return disparity;
}

}  // namespace pgt::stereo
