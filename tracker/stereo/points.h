#pragma once
// 3-D points in the ego frame by rectified reprojection, each with its left-image pixel
// (the reconstruction step needs both). Structure of arrays: `positions` hands over to the
// reconstruction API as is.
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "tracker/stereo/stereo_config.h"

namespace pgt::stereo {

struct PointCloud {
  std::vector<Eigen::Vector3f> positions;  // ego frame, metres (x right, y up, z forward)
  std::vector<Eigen::Vector2i> pixels;     // left-image (u = column, v = row) of each position

  std::size_t size() const { return positions.size(); }
};

// Points from a CV_16S SGBM disparity (4 fractional bits): Z = b f / d, then camera → ego.
// Pixels without a match (d <= 0 or below min_disparity) and depths beyond max_range_m are
// dropped. Order: row-major over the image.
PointCloud points_from_disparity(const cv::Mat& disparity16, const StereoCamera& camera,
                                 const StereoConfig& config);

// The ideal sensor's points: the rendered depth image (CV_32FC1, metres along the left
// optical axis, +inf or NaN where nothing was hit) turned into disparity d = b f / Z,
// perturbed by N(0, sigma_d_px²) when sigma_d_px > 0 (std::mt19937_64 seeded with `seed`),
// and reprojected exactly like points_from_disparity. Points whose perturbed disparity is
// <= 0 or whose depth exceeds max_range_m are dropped. Throws StereoError on an empty image,
// a wrong type or a size other than the camera's.
PointCloud points_from_depth(const cv::Mat& depth, const StereoCamera& camera, double sigma_d_px,
                             std::uint64_t seed);

}  // namespace pgt::stereo
