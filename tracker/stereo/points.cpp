#include "tracker/stereo/points.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <opencv2/core/utility.hpp>

#include "tracker/stereo/camera_model.h"
#include "tracker/stereo/disparity.h"

namespace pgt::stereo {
namespace {

// Per-row part of the reprojection: ego = R · ((u − cx) Z/f, (v − cy) Z/f, Z) + (0, h, 0)
// with Z = b f / d. For row v, everything but the column term is a multiple of Z, so one
// row costs a few multiply-adds per pixel.
struct RowProjector {
  float inv_f, cx, bf, height, r11, r12, r21, r22;  // r: rows y, z of R restricted to (y_c, z_c)

  RowProjector(const StereoCamera& camera)
      : inv_f(static_cast<float>(1.0 / camera.focal_px)),
        cx(static_cast<float>(camera.principal_u())),
        bf(static_cast<float>(camera.baseline_m * camera.focal_px)),
        height(static_cast<float>(camera.height_m)) {
    const Eigen::Matrix3f r = ego_from_left_camera(camera).linear();
    r11 = r(1, 1);
    r12 = r(1, 2);
    r21 = r(2, 1);
    r22 = r(2, 2);
  }
  // yc_per_z = (v − cy)/f. Returns the ego point of pixel column u at depth z.
  Eigen::Vector3f operator()(float u, float yc_per_z, float z) const {
    const float yc = yc_per_z * z;
    return {(u - cx) * inv_f * z, height + r11 * yc + r12 * z, r21 * yc + r22 * z};
  }
};

}  // namespace

PointCloud points_from_disparity(const cv::Mat& disparity16, const StereoCamera& camera,
                                 const StereoConfig& config) {
  if (disparity16.empty() || disparity16.type() != CV_16SC1) {
    throw StereoError("stereo: disparity must be a non-empty CV_16SC1 image (4 fractional bits)");
  }
  if (disparity16.cols != camera.width || disparity16.rows != camera.height) {
    throw StereoError("stereo: disparity size differs from the camera's");
  }
  const RowProjector project(camera);
  const float cy = static_cast<float>(camera.principal_v());
  // Smallest disparity kept, in 1/16 px: depth <= max_range_m, and at least one sub-pixel step.
  // The disparities are whole sixteenths, so the float bound becomes its integer ceiling.
  const float min_d16_real = std::max(
      {1.0f, static_cast<float>(kDisparityScale * camera.disparity_at_depth(camera.max_range_m)),
       kDisparityScale * static_cast<float>(config.min_disparity_px)});
  const auto min_d16 = static_cast<std::int16_t>(std::min(std::ceil(min_d16_real), 32767.0f));
  const int rows = disparity16.rows, cols = disparity16.cols;

  // Pass 1: kept pixels per row (a vectorisable count), so the cloud is allocated once, at its
  // size, and pass 2 can fill rows in parallel at known offsets.
  std::vector<std::size_t> row_start(static_cast<std::size_t>(rows) + 1, 0);
  for (int v = 0; v < rows; ++v) {
    const auto* row = disparity16.ptr<std::int16_t>(v);
    int kept = 0;
    for (int u = 0; u < cols; ++u) kept += row[u] >= min_d16;
    row_start[static_cast<std::size_t>(v) + 1] = row_start[static_cast<std::size_t>(v)] + static_cast<std::size_t>(kept);
  }
  PointCloud cloud;
  cloud.positions.resize(row_start.back());
  cloud.pixels.resize(row_start.back());

  // Pass 2: reproject the kept pixels only, row-major like the image.
  const float bf16 = project.bf * kDisparityScale;
  cv::parallel_for_(cv::Range(0, rows), [&](const cv::Range& range) {
    for (int v = range.start; v < range.end; ++v) {
      const auto* row = disparity16.ptr<std::int16_t>(v);
      const float yc_per_z = (static_cast<float>(v) - cy) * project.inv_f;
      Eigen::Vector3f* position = cloud.positions.data() + row_start[static_cast<std::size_t>(v)];
      Eigen::Vector2i* pixel = cloud.pixels.data() + row_start[static_cast<std::size_t>(v)];
      for (int u = 0; u < cols; ++u) {
        if (row[u] < min_d16) continue;
        *position++ = project(static_cast<float>(u), yc_per_z, bf16 / static_cast<float>(row[u]));
        *pixel++ = Eigen::Vector2i(u, v);
      }
    }
  });
  return cloud;
}

PointCloud points_from_depth(const cv::Mat& depth, const StereoCamera& camera, double sigma_d_px,
                             std::uint64_t seed) {
  if (depth.empty()) throw StereoError("ideal sensor: the depth image is empty");
  if (depth.type() != CV_32FC1) throw StereoError("ideal sensor: the depth image must be CV_32FC1 metres");
  if (depth.cols != camera.width || depth.rows != camera.height) {
    throw StereoError("ideal sensor: the depth image is " + std::to_string(depth.cols) + "x" +
                      std::to_string(depth.rows) + ", the camera is " + std::to_string(camera.width) + "x" +
                      std::to_string(camera.height));
  }
  if (!(sigma_d_px >= 0.0)) throw StereoError("ideal sensor: sigma_d_px must be >= 0");
  const RowProjector project(camera);
  const float cy = static_cast<float>(camera.principal_v());
  const float max_range = static_cast<float>(camera.max_range_m);
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> noise(0.0f, static_cast<float>(sigma_d_px));
  const bool noisy = sigma_d_px > 0.0;
  PointCloud cloud;
  cloud.positions.reserve(static_cast<std::size_t>(depth.total()));
  cloud.pixels.reserve(static_cast<std::size_t>(depth.total()));
  for (int v = 0; v < depth.rows; ++v) {
    const float* row = depth.ptr<float>(v);
    const float yc_per_z = (static_cast<float>(v) - cy) * project.inv_f;
    for (int u = 0; u < depth.cols; ++u) {
      float z = row[u];
      if (!(z > 0.0f) || !std::isfinite(z)) continue;  // sky, NaN, behind the camera
      if (noisy) {
        // Perturb disparity, not depth: the stereo error model of eq. 15.
        const float d = project.bf / z + noise(rng);
        if (!(d > 0.0f)) continue;
        z = project.bf / d;
      }
      if (z > max_range) continue;
      cloud.positions.push_back(project(static_cast<float>(u), yc_per_z, z));
      cloud.pixels.emplace_back(u, v);
    }
  }
  return cloud;
}

}  // namespace pgt::stereo
