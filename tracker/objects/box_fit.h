#pragma once
// Bird's-eye geometry of one obstacle: its points binned on a lattice, the L-shape box that best
// explains them, and the reference measurement a track takes from them (docs/tracks.md).
//
// Ego frame (x right, z forward), metres; the camera is at the origin. A box is given by the angle
// of its first axis a1 = (cos, sin) in [0, pi) and its second axis a2 = (-sin, cos); extents,
// ends and centres are along those axes.
#include <array>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "tracker/objects/object_config.h"

namespace pgt::objects {

// One occupied lattice cell of a cluster: its mean point, how many points fell in it and the
// highest of them above the road (+infinity where the points came without heights).
struct CellPoint {
  Eigen::Vector2d xz = Eigen::Vector2d::Zero();
  int points = 0;
  double top_m = std::numeric_limits<double>::infinity();
};
using Cluster = std::vector<CellPoint>;

// Bins bird's-eye points on a lattice of `cell_m`: each cell keeps the mean of its points and,
// given each point's height above the road in `heights_m` (one per point; empty: not known), the
// highest.
Cluster bin_points(const std::vector<Eigen::Vector2d>& points_xz, double cell_m, const std::vector<double>& heights_m = {});

// The highest point of the cluster above the road (+infinity where not known).
double highest_m(const Cluster& cluster);

// The L-shape fit of Zhang et al. (IV 2017), search-based with the closeness criterion: the angle
// in [0, pi/2) whose rectangle's edges the cells lie closest to, each cell scoring 1 / its distance
// to the nearer edge, that distance taken as at least `min_distance_m`. Returns the angle (rad).
double l_shape_angle(const Cluster& cluster, double step_deg, double min_distance_m);

// The rectangle of the cluster with first axis at angle_rad: along each axis, the outermost cells
// with end_support_cells more cells within 1.5 cell_m each beyond them (stray cells are skipped).
struct Box {
  double angle_rad = 0;                    // a1's angle
  std::array<double, 2> lo{}, hi{};        // ends along a1, a2 (m, projections of the cells)
  Eigen::Vector2d centre() const;          // of the rectangle lo..hi
  std::array<double, 2> span() const { return {hi[0] - lo[0], hi[1] - lo[1]}; }
};
Box box_at(const Cluster& cluster, double angle_rad, int end_support_cells, double cell_m);

Eigen::Vector2d axis(double angle_rad, int i);  // a1 (i = 0) or a2 (i = 1)

// Which ends of a box show the object's own boundary. An end is cut when its cells come within the
// margin of an edge of the view (or of its range) that the end's direction points out of; the end that faces the camera is seen directly;
// the far end is seen along the side that faces the camera, unless that side is seen more obliquely
// than side_view_min_deg.
struct EndsSeen {
  std::array<std::array<bool, 2>, 2> seen{};  // [axis][0: lo end, 1: hi end]
};
EndsSeen ends_seen(const Cluster& cluster, const Box& box, const SensorView& view, const ObjectConfig& config);

// The box with each end that faces the camera (the camera lies beyond it along its axis), on an
// axis within `max_angle_deg` of the ray to the box centre and on a face at least `min_width_m`
// wide (the box's span along the other axis), moved inwards to where `rank_points` of the
// cluster's points lie at or beyond it, never past the other end. SGBM puts a few points in front
// of a face (on follow_leader's leader, 6-14 of 4,900 points up to 0.2 m in front of it in frames
// 2-11, while the points' 40th nearest stays put), and its disparity's tails smear an oblique face
// along the ray (crossing_225deg's front end 0.7-1.1 m ahead of the car at 20 m): the outermost
// supported cell follows both. 0 points leaves the box as it is.
Box with_face_ends(const Cluster& cluster, const Box& box, int rank_points, double min_width_m, double max_angle_deg = 90.0);

// How a track whose heading is known measures the faces it sees (object_tracker.cpp): their ends
// where face_end_rank_points are reached (with_face_ends, within face_end_max_angle_deg of the
// ray), and the disparity noise of the head-on ones at
// least face_min_width_m wide, which falls below face_disparity_sigma_px while their disparity
// holds still (ObjectConfig::face_steady_sigma_px).
struct HeadOnFaces {
  bool ranked_ends = false;
  double wide_face_sigma_px = 0;  // 0: face_disparity_sigma_px
};

// The track's reference measurement of a cluster: the centre of a box of the track's extents,
// placed by the ends that are seen (both: their middle; one: that end shifted by half the extent;
// none: the middle of the cells), with the stereo noise of each end (eq. 15-17). The track is
// updated with the ends themselves (object_tracker.cpp); the centre gates the association.
struct ReferenceMeasurement {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  Box box;                                   // the cluster's box along the track's axes
  EndsSeen ends;
  std::array<int, 2> anchor{};               // per axis: -1 lo end, +1 hi end, 0 both or none
  std::array<std::array<double, 2>, 2> end_variance{};  // [axis][lo, hi]: stereo noise along the axis, m^2
};
// `cut_along`: ends of the first axis ([0] lo, [1] hi) beyond which the object goes on (cells the
// track left out as beyond its box): not seen, whatever the view.
ReferenceMeasurement reference_measurement(const Cluster& cluster, double angle_rad, const std::array<double, 2>& extent,
                                           const SensorView& view, const ObjectConfig& config,
                                           const HeadOnFaces& faces = {}, const std::array<bool, 2>& cut_along = {});

// Position noise (covariance, m^2) of a stereo point at p: along the ray z^2 sigma_d / (b f), across
// it |p| sigma_px / f with the same pixel sigma, plus the floor in quadrature.
Eigen::Matrix2d stereo_covariance(const Eigen::Vector2d& p, const SensorView& view, const ObjectConfig& config);

}  // namespace pgt::objects
