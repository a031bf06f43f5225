#pragma once
// The road surface estimated from the points themselves (not taken from the simulator), so
// that camera height and pitch errors show up as they would on a car: a RANSAC plane on the
// near points (seeded) refined by least squares.
#include <Eigen/Core>

#include "tracker/stereo/points.h"
#include "tracker/stereo/stereo_config.h"

namespace pgt::stereo {

struct RoadPlane {
  // Road points p satisfy normal · p = offset_m (ego frame); normal is unit length, pointing up.
  Eigen::Vector3f normal{0.0f, 1.0f, 0.0f};
  float offset_m = 0.0f;
  bool fitted = false;     // false: too few road points, the nominal road y = 0 is used
  int inliers = 0;         // points supporting the refined plane
  float rms_m = 0.0f;      // RMS point-to-plane distance of the inliers

  // Signed height of an ego point above the road, metres (along the normal).
  float height_above(const Eigen::Vector3f& p) const { return normal.dot(p) - offset_m; }
  // The left camera's height above this road, metres (its true height if the fit is right,
  // whatever the nominal rig says).
  double camera_height_m(const StereoCamera& camera) const;
  // The optical axis' angle below this road plane, degrees (the true pitch if the fit is right).
  double camera_pitch_deg(const StereoCamera& camera) const;
};

// Candidates: points with z in [road_min_z_m, road_max_z_m], |x| <= road_max_abs_x_m and
// |y| <= road_prior_band_m. RANSAC (road_ransac_iterations 3-point hypotheses drawn with
// std::mt19937 seeded with road_ransac_seed from, and scored on, a deterministic subsample of
// at most road_ransac_sample_points candidates: every k-th in the cloud's order; hypotheses
// tilted more than road_max_tilt_deg are rejected), then two rounds of least squares
// y = a + b z + c x on every candidate within road_inlier_threshold_m. No copy of the cloud.
RoadPlane fit_road(const PointCloud& cloud, const StereoConfig& config);

}  // namespace pgt::stereo
