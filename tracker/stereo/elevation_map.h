#pragma once
// The elevation map on the tracking grid and the raw obstacle grid derived from it (paper
// section VI, its reference [16]): per cell the height above the fitted road and the point
// density; a cell is an obstacle when enough points stand between the height thresholds.
#include <cstdint>
#include <vector>

#include "tracker/grid/grid_geometry.h"
#include "tracker/grid/measurement.h"
#include "tracker/stereo/points.h"
#include "tracker/stereo/road.h"
#include "tracker/stereo/stereo_config.h"

namespace pgt::stereo {

struct ElevationMap {
  grid::GridGeometry geometry;
  // Per cell, row-major like the grid. Highest point above the road among points no higher
  // than max_obstacle_height_m (metres; −inf where the cell has no such point).
  std::vector<float> max_height_m;
  std::vector<std::uint32_t> point_count;     // every point falling in the cell
  std::vector<std::uint32_t> obstacle_count;  // points with height in [min, max]_obstacle_height_m
};

// Bins the points by (x, z) into the grid; heights are signed distances to `road`.
ElevationMap build_elevation_map(const PointCloud& cloud, const RoadPlane& road, const grid::GridGeometry& geometry,
                                 const StereoConfig& config);

// Density normalisation (documented choice of the issue): the number of points a vertical,
// camera-facing surface density_reference_height_m tall and one cell wide puts into the cell
// at range z. It covers DX·f/z columns and H·f/z rows; eq. 15's depth error σ_z = z²σ_d/(b f)
// (σ_d = density_sigma_d_px) spreads those points over rows, and the cell keeps the share
// erf(DZ / (2√2 σ_z)) of a Gaussian centred on it. Range z is the cell's row centre (depth
// along the optical axis equals z for zero pitch; the difference is ignored).
double expected_vertical_surface_count(double z_m, const StereoCamera& camera, const grid::GridGeometry& geometry,
                                       const StereoConfig& config);
// Obstacle points a cell at range z needs: max(min_points_per_cell,
// ceil(min_density_ratio · expected_vertical_surface_count(z))).
std::uint32_t obstacle_count_threshold(double z_m, const StereoCamera& camera, const grid::GridGeometry& geometry,
                                       const StereoConfig& config);

// Range z from which the road at x = 0 is in the image (bottom pixel row), metres.
double ground_visible_from_m(const StereoCamera& camera);

// 1 where the camera pair can observe a cell: the road point at the cell's centre projects
// into the left image inside the columns SGBM can match (valid_disparity_columns) and inside
// the rows (so beyond ground_visible_from_m), its disparity lies in the search range, and its
// depth is at most max_range_m. The same mask serves both sensors (the ideal sensor is an
// ideal matcher of the same rig).
std::vector<std::uint8_t> field_of_view(const StereoCamera& camera, const grid::GridGeometry& geometry,
                                        const StereoConfig& config);

// The measurement: occupied = obstacle_count >= obstacle_count_threshold(row centre z);
// in_view copied from `in_view` (from field_of_view; size must be the cell count).
grid::MeasurementGrid obstacle_grid(const ElevationMap& map, const StereoCamera& camera,
                                    const StereoConfig& config, const std::vector<std::uint8_t>& in_view);

}  // namespace pgt::stereo
