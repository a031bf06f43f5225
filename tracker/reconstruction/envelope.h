#pragma once
// Geometry-based orientation (section VIII.B, the method prior to motion): the envelope of
// the obstacle's bird's-eye points and its visible sides. Stereo sees one face or an L of two
// faces, never the whole outline, so the minimum-area rectangle is ill-posed (an L's hull is
// a right triangle: the rectangles along its legs and along its hypotenuse have the same
// area). Instead the rectangle's axes are chosen so the points lie closest to its sides
// (L-shape fitting by the closeness criterion): each point counts its distance to the
// nearest side of the axis-aligned envelope; the axis angle minimising the sum wins. The
// result has the 180° ambiguity of any shape-based orientation.
#include <array>
#include <vector>

#include <Eigen/Core>

namespace pgt::recon {

struct OrientedRectangle {
  Eigen::Vector2f centre_xz = Eigen::Vector2f::Zero();
  float orientation_deg = 0.0f;  // direction of the length axis, atan2(dz, dx) in degrees
  float length_m = 0.0f;         // extent along orientation
  float width_m = 0.0f;          // extent perpendicular to it
  std::array<Eigen::Vector2f, 4> corners_xz{};  // counter-clockwise in (x, z)
};

// The rectangle with its length axis along orientation_deg that encloses the points.
OrientedRectangle enclosing_rectangle(const std::vector<Eigen::Vector2f>& points_xz, float orientation_deg);

// Visible-sides rectangle of bird's-eye points: axis angle searched over [0°, 90°) in
// coarse_step_deg, then refined in fine_step_deg around the best; at most max_points points
// (an even stride through them) enter the search. The orientation is that of the longer
// side, in [0, 180). Fewer than two distinct points give a zero-size rectangle.
OrientedRectangle visible_sides_rectangle(const std::vector<Eigen::Vector2f>& points_xz,
                                          float coarse_step_deg = 5.0f, float fine_step_deg = 0.5f,
                                          int max_points = 256);

}  // namespace pgt::recon
