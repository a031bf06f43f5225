#pragma once
// Section VIII.A: each stereo 3-D point is augmented with the velocity of the tracking-grid
// cell it falls in, giving position (x, y, z) plus motion (magnitude, orientation).
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "tracker/grid/cell_estimates.h"
#include "tracker/reconstruction/reconstruction_config.h"

namespace pgt::recon {

// What the tracker says about a point's motion. kUnknown (no velocity estimate, or outside
// the tracking grid) is kept apart from kStatic (a measured speed below the threshold):
// Fig. 7's special cases treat "no information" and "not moving" differently.
enum class MotionState : std::uint8_t { kUnknown = 0, kStatic, kMoving };

struct AugmentedPoint {
  Eigen::Vector3f position = Eigen::Vector3f::Zero();  // ego frame x right, y up, z forward, m
  float speed_mps = 0.0f;        // |(vx, vz)| of the tracking cell, ground-relative
  float orientation_deg = 0.0f;  // atan2(vz, vx) in [0, 360); meaningful only when moving
  MotionState motion = MotionState::kUnknown;
  int source_index = 0;          // index into the input point vector (to recover the pixel)

  bool has_motion() const { return motion == MotionState::kMoving; }
};

// Orientation of a ground velocity, degrees in [0, 360): 0 right, 90 away, 270 approaching.
float orientation_deg(float vx_mps, float vz_mps);

// Augments the points whose height lies in [min_height_m, max_height_m] (road points and
// overhangs are dropped; source_index keeps the link to the input). Points outside the
// tracking grid are kept with MotionState::kUnknown.
std::vector<AugmentedPoint> augment_points(const std::vector<Eigen::Vector3f>& points_ego,
                                           const grid::CellEstimates& cells,
                                           const ReconstructionConfig& config);

}  // namespace pgt::recon
