#include "tracker/stereo/road.h"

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

// Least squares y = a + b z + c x over the inliers of `plane`; the road is near horizontal,
// so regressing height on (x, z) is well conditioned and cheap (3×3 normal equations).
bool refine(const std::vector<Eigen::Vector3f>& candidates, float threshold, Plane& plane, int& inliers,
            float& rms) {
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d aty = Eigen::Vector3d::Zero();
  int count = 0;
  for (const auto& p : candidates) {
    if (std::abs(plane.normal.dot(p) - plane.offset) > threshold) continue;
    const Eigen::Vector3d row(1.0, p.z(), p.x());
    ata.noalias() += row * row.transpose();
    aty.noalias() += row * static_cast<double>(p.y());
    ++count;
  }
  if (count < 3) return false;
  const Eigen::Vector3d abc = ata.ldlt().solve(aty);
  if (!abc.allFinite()) return false;
  // y − c x − b z = a  →  n = (−c, 1, −b) / |·|, offset = a / |·|.
  const Eigen::Vector3d n(-abc(2), 1.0, -abc(1));
  const double norm = n.norm();
  plane.normal = (n / norm).cast<float>();
  plane.offset = static_cast<float>(abc(0) / norm);
  double sum_sq = 0.0;
  inliers = 0;
  for (const auto& p : candidates) {
    const float distance = plane.normal.dot(p) - plane.offset;
    if (std::abs(distance) > threshold) continue;
    sum_sq += static_cast<double>(distance) * distance;
    ++inliers;
  }
  rms = inliers ? static_cast<float>(std::sqrt(sum_sq / inliers)) : 0.0f;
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
  const float z_min = static_cast<float>(config.road_min_z_m);
  const float z_max = static_cast<float>(config.road_max_z_m);
  const float x_max = static_cast<float>(config.road_max_abs_x_m);
  const float band = static_cast<float>(config.road_prior_band_m);
  std::vector<Eigen::Vector3f> candidates;
  candidates.reserve(cloud.size() / 2);
  for (const auto& p : cloud.positions) {
    if (p.z() >= z_min && p.z() <= z_max && std::abs(p.x()) <= x_max && std::abs(p.y()) <= band) {
      candidates.push_back(p);
    }
  }
  RoadPlane road;  // nominal y = 0 unless the fit succeeds
  if (static_cast<int>(candidates.size()) < config.road_min_inliers) return road;

  std::mt19937 rng(static_cast<std::uint32_t>(config.road_ransac_seed));
  std::uniform_int_distribution<std::size_t> pick(0, candidates.size() - 1);
  std::vector<Eigen::Vector3f> sample;
  const std::size_t sample_size =
      std::min(candidates.size(), static_cast<std::size_t>(config.road_ransac_sample_points));
  sample.reserve(sample_size);
  for (std::size_t i = 0; i < sample_size; ++i) sample.push_back(candidates[pick(rng)]);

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

  int inliers = 0;
  float rms = 0.0f;
  for (int round = 0; round < 2; ++round) {
    if (!refine(candidates, threshold, best, inliers, rms)) return road;
  }
  if (inliers < config.road_min_inliers || best.normal.y() < min_cos_tilt) return road;
  road.normal = best.normal;
  road.offset_m = best.offset;
  road.fitted = true;
  road.inliers = inliers;
  road.rms_m = rms;
  return road;
}

}  // namespace pgt::stereo
