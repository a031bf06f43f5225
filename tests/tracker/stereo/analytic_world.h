#pragma once
// An analytic stereo world for the tests and the benchmark (grid_map's "analytical worlds"):
// a ray caster that intersects every pixel ray of either eye with a textured road plane
// y = 0 and textured axis-aligned boxes, giving both grey images, the exact left depth and
// the exact ego-frame hit point of every left pixel. The texture is band-limited value noise
// in world coordinates, so both eyes see the same surface pattern and SGBM can match it.
// Geometry here is written independently of tracker/stereo's camera model on purpose.
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "tracker/stereo/stereo_config.h"

namespace pgt::stereo::testing {

struct Box {
  Eigen::Vector3d min;  // ego frame, metres
  Eigen::Vector3d max;
};

struct World {
  std::vector<Box> boxes;
  bool road = true;             // the textured plane y = 0
  std::uint32_t texture_seed = 7;
};

struct RenderedPair {
  cv::Mat left, right;  // CV_8UC1
  cv::Mat depth;        // CV_32FC1: depth along the left optical axis, +inf for sky
  cv::Mat hit;          // CV_32FC3: ego-frame hit point of each left pixel (NaN for sky)
  cv::Mat object;       // CV_32SC1: -1 sky, 0 road, k = box k-1
};

// Renders `world` as seen by the rig `camera` (its true pose: height_m, pitch_deg).
RenderedPair render(const World& world, const StereoCamera& camera);

}  // namespace pgt::stereo::testing
