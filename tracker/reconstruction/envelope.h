#pragma once
// Geometry-based orientation (section VIII.B, the method prior to motion): the bird's-eye
// envelope of an obstacle's points. We take the minimum-area enclosing rectangle of the
// convex hull (rotating calipers: the optimum has a side collinear with a hull edge); with
// stereo, the hull is the visible L (or single face) of the object, whose sides the
// rectangle follows. The result has the 180° ambiguity of any shape-based orientation.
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

// Convex hull (x, z) by Andrew's monotone chain, counter-clockwise, no collinear points.
std::vector<Eigen::Vector2f> convex_hull(std::vector<Eigen::Vector2f> points_xz);

// The rectangle with its length axis along orientation_deg that encloses the points.
OrientedRectangle enclosing_rectangle(const std::vector<Eigen::Vector2f>& points_xz, float orientation_deg);

// Minimum-area rectangle of a convex hull; its orientation is that of the longer side,
// reported in [0, 180). A single point or a segment gives a zero-width rectangle.
OrientedRectangle minimum_area_rectangle(const std::vector<Eigen::Vector2f>& hull_xz);

}  // namespace pgt::recon
