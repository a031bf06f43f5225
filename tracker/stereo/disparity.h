#pragma once
// Dense disparity by semi-global matching (cv::StereoSGBM), the first step of the front end.
#include <vector>

#include <opencv2/core.hpp>

#include "tracker/stereo/stereo_config.h"

namespace cv {
class StereoSGBM;
}

namespace pgt::stereo {

// Throws StereoError unless left and right are non-empty CV_8UC1 images of the camera's size.
void check_stereo_pair(const cv::Mat& left, const cv::Mat& right, const StereoCamera& camera);

// Left-image columns [first, last] where the matcher can produce a disparity at all: the
// leftmost min_disparity + num_disparities − 1 columns have no partner in the right image, half
// a matching block is lost at either border, and the discontinuity filter drops
// discontinuity_radius_px more beside the unmatched band and the last column's holes.
struct ValidColumns {
  int first = 0;
  int last = 0;
};
ValidColumns valid_disparity_columns(const StereoCamera& camera, const StereoConfig& config);

// Owns one matcher so that its working buffers are reused frame after frame.
class DisparityMatcher {
 public:
  DisparityMatcher(const StereoCamera& camera, const StereoConfig& config);
  // CV_16SC1 disparity of the left image with 4 fractional bits (disparity px = value / 16);
  // values below min_disparity·16 mark pixels without a match (also where the left image
  // lacks texture, see StereoConfig::min_texture_grey, and at depth discontinuities, see
  // StereoConfig::discontinuity_radius_px).
  cv::Mat compute(const cv::Mat& left, const cv::Mat& right);

 private:
  StereoCamera camera_;
  StereoConfig config_;
  cv::Ptr<cv::StereoSGBM> sgbm_;
  cv::Mat scratch_[3];  // reused frame after frame by the two filters
  std::vector<double> refine_sums_;  // reused by the sub-pixel refinement
  std::vector<int> refine_runs_[2];
};

// CV_8UC1 mask, 255 where the mean |∂I/∂u| of `left` over a window_px square reaches
// min_grey (the texture check of DisparityMatcher).
cv::Mat texture_mask(const cv::Mat& left, double min_grey, int window_px);

// CV_8UC1 mask, 255 where the (2·radius_px + 1)² square around a pixel of `disparity16`
// (CV_16S, 4 fractional bits) holds a pixel without a match (below min_disparity_px·16) or
// matched disparities spanning more than max_step_px (the discontinuity filter of
// DisparityMatcher). Pixels beyond the image border do not count. radius_px 0: all zero.
cv::Mat discontinuity_mask(const cv::Mat& disparity16, int radius_px, double max_step_px, int min_disparity_px);

// Sub-pixel scale of the CV_16S disparity (4 fractional bits).
constexpr float kDisparityScale = 16.0f;

}  // namespace pgt::stereo
