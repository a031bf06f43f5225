#include "tracker/stereo/disparity.h"

#include <algorithm>
#include <opencv2/calib3d.hpp>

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

DisparityMatcher::DisparityMatcher(const StereoCamera& camera, const StereoConfig& config) : camera_(camera) {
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
  return disparity;
}

}  // namespace pgt::stereo
