#pragma once
// The rectified left camera's pose in the ego frame and the pinhole reprojection used by the
// stereo and ideal sensors alike (so that they differ only in where the depths come from).
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "tracker/stereo/stereo_config.h"

namespace pgt::stereo {

// Rigid transform ego ← left camera. Camera x = ego x; the optical axis (camera z) points
// along (0, −sin θ, cos θ) and camera y (down) along (0, −cos θ, −sin θ) for pitch θ (down
// positive); the centre is at (0, height_m, 0).
inline Eigen::Isometry3f ego_from_left_camera(const StereoCamera& camera) {
  const float pitch = static_cast<float>(camera.pitch_deg * M_PI / 180.0);
  const float s = std::sin(pitch);
  const float c = std::cos(pitch);
  Eigen::Matrix3f rotation;
  rotation << 1.0f, 0.0f, 0.0f,  //
      0.0f, -c, -s,              //
      0.0f, -s, c;
  Eigen::Isometry3f pose = Eigen::Isometry3f::Identity();
  pose.linear() = rotation;
  pose.translation() = Eigen::Vector3f(0.0f, static_cast<float>(camera.height_m), 0.0f);
  return pose;
}

// Rectified reprojection of left-image pixel (u, v) at depth Z (metres along the optical
// axis): camera-frame point ((u − cx) Z / f, (v − cy) Z / f, Z).
inline Eigen::Vector3f camera_point(const StereoCamera& camera, float u, float v, float depth_m) {
  const float inv_f = static_cast<float>(1.0 / camera.focal_px);
  return {(u - static_cast<float>(camera.principal_u())) * depth_m * inv_f,
          (v - static_cast<float>(camera.principal_v())) * depth_m * inv_f, depth_m};
}

// Eq. 15: depth uncertainty of a rectified pair, σ_z = z² σ_d / (b f), metres.
inline double depth_sigma_m(const StereoCamera& camera, double depth_m, double sigma_d_px) {
  return depth_m * depth_m * sigma_d_px / (camera.baseline_m * camera.focal_px);
}

}  // namespace pgt::stereo
