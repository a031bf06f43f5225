#pragma once
// Pure frame conversions between SUMO's conventions and the ego frame (docs/architecture.md, "Frames, units, conventions").
// No libsumo: tested against closed-form answers.
#include <optional>
#include <vector>

#include "sim/sim_types.h"

namespace pgt::sim {

// SUMO's navigational angle (degrees, 0 = north, clockwise) to a heading (rad, CCW from east).
double heading_from_sumo_angle(double angle_deg);

Eigen::Vector2d direction(double heading_rad);

// SUMO reports the front-bumper centre; the box centre lies length/2 behind it.
Eigen::Vector2d box_centre_from_front(const Eigen::Vector2d& front, double heading_rad, double length_m);

// The ego-frame origin: on the road below the left camera, baseline/2 left of the front bumper.
Pose2 rig_pose_from_front(const Pose2& front, double baseline_m);

// Speed of a point offset `left_offset_m` to the left of a reference point moving at
// speed v with yaw rate w: v - w * left_offset (a left turn slows the inner, left point).
double offset_point_speed(double speed_mps, double yaw_rate_rps, double left_offset_m);

// World <-> ego-frame transform for one rig pose.
class EgoTransform {
 public:
  explicit EgoTransform(const Pose2& rig);
  Eigen::Vector2d point_to_ego(const Eigen::Vector2d& world) const;    // (x right, z forward)
  Eigen::Vector2d vector_to_ego(const Eigen::Vector2d& world) const;   // rotation only
  double heading_to_ego(double heading_world_rad) const;                // atan2(dz, dx)
 private:
  Eigen::Vector2d origin_, forward_, right_;
};

// Local geometry of a polyline path (a SUMO lane shape) at a point on it.
struct PathGeometry {
  double heading_rad = 0;       // tangent, in the direction of the polyline
  double curvature_per_m = 0;   // signed: > 0 turns left (CCW)
};

// Tangent and curvature at `point` (on or next to `shape`), from the circle through the
// shape's vertices within +-window_m of arc length around it. Vertices of netconvert's
// arcs lie on the true circle, so this is exact where interpolated points between them
// (chords) would not be, and it does not jump by one segment's angle at every vertex the
// way SUMO's own per-segment angle does. Fewer than three vertices in the window, or
// collinear ones: straight, with the segment's direction. nullopt for a degenerate shape.
std::optional<PathGeometry> path_geometry_at(const std::vector<Eigen::Vector2d>& shape,
                                             const Eigen::Vector2d& point, double window_m = 5.0);

}  // namespace pgt::sim
