#include "tracker/stereo/road.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/Dense>

#include "tracker/stereo/camera_model.h"

namespace pgt::stereo {
namespace {

struct Plane {
  Eigen::Vector3f normal;
  float offset;
};

// The candidate region: near, within the lane band, and within the prior band around y = 0.
struct CandidateRegion {
  float z_min, z_max, x_max, band;
  explicit CandidateRegion(const StereoConfig& c)
      : z_min(static_cast<float>(c.road_min_z_m)),
        z_max(static_cast<float>(c.road_max_z_m)),
        x_max(static_cast<float>(c.road_max_abs_x_m)),
        band(static_cast<float>(c.road_prior_band_m)) {}
  bool contains(const Eigen::Vector3f& p) const {
    return p.z() >= z_min && p.z() <= z_max && std::abs(p.x()) <= x_max && std::abs(p.y()) <= band;
  }
};

// Least squares y = a + b z + c x over the candidates within `threshold` of `plane`, in one pass
// over the cloud (no copy of the candidates); the road is near horizontal, so regressing height
// on (x, z) is well conditioned and cheap (3×3 normal equations from nine running sums).
bool refine(const std::vector<Eigen::Vector3f>& points, const CandidateRegion& region, float threshold, Plane& plane) {
  double n = 0, sz = 0, sx = 0, szz = 0, szx = 0, sxx = 0, sy = 0, szy = 0, sxy = 0;
  for (const auto& p : points) {
    if (!region.contains(p) || std::abs(plane.normal.dot(p) - plane.offset) > threshold) continue;
    const double x = p.x(), y = p.y(), z = p.z();
    n += 1.0;
    sz += z;
    sx += x;
    szz += z * z;
    szx += z * x;
    sxx += x * x;
    sy += y;
    szy += z * y;
    sxy += x * y;
  }
  if (n < 3.0) return false;
  Eigen::Matrix3d ata;
  ata << n, sz, sx, sz, szz, szx, sx, szx, sxx;
  const Eigen::Vector3d abc = ata.ldlt().solve(Eigen::Vector3d(sy, szy, sxy));
  if (!abc.allFinite()) return false;
  // y − c x − b z = a  →  n = (−c, 1, −b) / |·|, offset = a / |·|.
  const Eigen::Vector3d normal(-abc(2), 1.0, -abc(1));
  const double norm = normal.norm();
  plane.normal = (normal / norm).cast<float>();
  plane.offset = static_cast<float>(abc(0) / norm);
  return true;
}

}  // namespace

double RoadPlane::camera_height_m(const StereoCamera& camera) const {
  return height_above(ego_from_left_camera(camera).translation());
}

double RoadPlane::camera_pitch_deg(const StereoCamera& camera) const {
  const Eigen::Vector3f axis = ego_from_left_camera(camera).linear().col(2);
  return std::asin(std::clamp(-normal.dot(axis), -1.0f, 1.0f)) * 180.0 / M_PI;
}

RoadPlane fit_road(const PointCloud& cloud, const StereoConfig& config) {
  const CandidateRegion region(config);
  RoadPlane road;  // nominal y = 0 unless the fit succeeds

  // A fixed-size deterministic subsample for the hypotheses: every stride-th candidate in the
  // cloud's (row-major image) order, which spreads it evenly over the road's image area.
  std::size_t candidates = 0;
  for (const auto& p : cloud.positions) candidates += region.contains(p);
  if (candidates < static_cast<std::size_t>(config.road_min_inliers) || candidates < 3) return road;
  const auto sample_size = static_cast<std::size_t>(config.road_ransac_sample_points);
  const std::size_t stride = (candidates + sample_size - 1) / sample_size;
  std::vector<Eigen::Vector3f> sample;
  sample.reserve(std::min(candidates, sample_size));
  std::size_t skip = 0;
  for (const auto& p : cloud.positions) {
    if (!region.contains(p)) continue;
    if (skip == 0) {
      sample.push_back(p);
      skip = stride;
    }
    --skip;
  }

  // RANSAC: 3-point hypotheses drawn from the sample with the seeded generator, scored on it.
  std::mt19937 rng(static_cast<std::uint32_t>(config.road_ransac_seed));
  const float threshold = static_cast<float>(config.road_inlier_threshold_m);
  const float min_cos_tilt = static_cast<float>(std::cos(config.road_max_tilt_deg * M_PI / 180.0));
  std::uniform_int_distribution<std::size_t> pick_sample(0, sample.size() - 1);
  Plane best{{0.0f, 1.0f, 0.0f}, 0.0f};
  int best_support = -1;
  for (int iteration = 0; iteration < config.road_ransac_iterations; ++iteration) {
    const Eigen::Vector3f& a = sample[pick_sample(rng)];
    const Eigen::Vector3f& b = sample[pick_sample(rng)];
    const Eigen::Vector3f& c = sample[pick_sample(rng)];
    Eigen::Vector3f n = (b - a).cross(c - a);
    const float norm = n.norm();
    if (!(norm > 1e-6f)) continue;  // degenerate (collinear or repeated) sample
    n /= norm;
    if (n.y() < 0.0f) n = -n;
    if (n.y() < min_cos_tilt) continue;  // a wall or a box side, not the road
    const float offset = n.dot(a);
    int support = 0;
    for (const auto& p : sample) support += std::abs(n.dot(p) - offset) <= threshold;
    if (support > best_support) {
      best_support = support;
      best = {n, offset};
    }
  }
  if (best_support < 3) return road;

  // Two rounds of least squares on every candidate, then the final plane's support.
  for (int round = 0; round < 2; ++round) {
    if (!refine(cloud.positions, region, threshold, best)) return road;
  }
  double sum_sq = 0.0;
  int inliers = 0;
  for (const auto& p : cloud.positions) {
    if (!region.contains(p)) continue;
    const float distance = best.normal.dot(p) - best.offset;
    if (std::abs(distance) > threshold) continue;
    sum_sq += static_cast<double>(distance) * distance;
    ++inliers;
  }
  if (inliers < config.road_min_inliers || best.normal.y() < min_cos_tilt) return road;
  road.normal = best.normal;
  road.offset_m = best.offset;
  road.fitted = true;
  road.inliers = inliers;
  road.rms_m = static_cast<float>(std::sqrt(sum_sq / inliers));
  return road;
}

}  // namespace pgt::stereo
