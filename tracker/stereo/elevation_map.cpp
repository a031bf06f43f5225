#include "tracker/stereo/elevation_map.h"

#include <cmath>
#include <limits>

#include "tracker/stereo/camera_model.h"
#include "tracker/stereo/disparity.h"

namespace pgt::stereo {

ElevationMap build_elevation_map(const PointCloud& cloud, const RoadPlane& road, const grid::GridGeometry& geometry,
                                 const StereoConfig& config) {
  ElevationMap map;
  map.geometry = geometry;
  const auto cells = static_cast<std::size_t>(geometry.cell_count());
  map.max_height_m.assign(cells, -std::numeric_limits<float>::infinity());
  map.point_count.assign(cells, 0);
  map.obstacle_count.assign(cells, 0);
  const float min_height = static_cast<float>(config.min_obstacle_height_m);
  const float max_height = static_cast<float>(config.max_obstacle_height_m);
  for (const auto& p : cloud.positions) {
    const auto cell = geometry.cell_of(p.x(), p.z());
    if (!cell) continue;
    const auto index = static_cast<std::size_t>(*cell);
    const float height = road.height_above(p);
    ++map.point_count[index];
    if (height > max_height) continue;  // overhanging structure: not a drivable-space obstacle
    if (height > map.max_height_m[index]) map.max_height_m[index] = height;
    if (height >= min_height) ++map.obstacle_count[index];
  }
  return map;
}

double expected_vertical_surface_count(double z_m, const StereoCamera& camera, const grid::GridGeometry& geometry,
                                       const StereoConfig& config) {
  const double columns = geometry.cell_size_m * camera.focal_px / z_m;
  const double rows = config.density_reference_height_m * camera.focal_px / z_m;
  const double sigma_z = depth_sigma_m(camera, z_m, config.density_sigma_d_px);  // eq. 15
  const double share = sigma_z > 0.0 ? std::erf(geometry.cell_size_m / (2.0 * std::sqrt(2.0) * sigma_z)) : 1.0;
  return columns * rows * share;
}

std::uint32_t obstacle_count_threshold(double z_m, const StereoCamera& camera, const grid::GridGeometry& geometry,
                                       const StereoConfig& config) {
  const double needed = std::ceil(config.min_density_ratio * expected_vertical_surface_count(z_m, camera, geometry, config));
  return static_cast<std::uint32_t>(std::max<double>(config.min_points_per_cell, needed));
}

double ground_visible_from_m(const StereoCamera& camera) {
  const double below_axis = std::atan((camera.height - 1 - camera.principal_v()) / camera.focal_px);
  const double below_horizon = camera.pitch_deg * M_PI / 180.0 + below_axis;
  if (below_horizon <= 0.0) return std::numeric_limits<double>::infinity();
  return camera.height_m / std::tan(below_horizon);
}

std::vector<std::uint8_t> field_of_view(const StereoCamera& camera, const grid::GridGeometry& geometry,
                                        const StereoConfig& config) {
  require_valid(camera, config);
  const Eigen::Isometry3d camera_from_ego = ego_from_left_camera(camera).cast<double>().inverse();
  const ValidColumns columns = valid_disparity_columns(camera, config);
  const double min_disparity = std::max(config.min_disparity_px, 0);
  const double max_disparity = config.min_disparity_px + config.num_disparities - 1;
  std::vector<std::uint8_t> in_view(static_cast<std::size_t>(geometry.cell_count()), 0);
  for (int row = 0; row < geometry.rows; ++row) {
    for (int col = 0; col < geometry.cols; ++col) {
      const Eigen::Vector3d p = camera_from_ego * Eigen::Vector3d(geometry.col_centre_x(col), 0.0, geometry.row_centre_z(row));
      if (!(p.z() > 0.0) || p.z() > camera.max_range_m) continue;
      const double u = camera.principal_u() + camera.focal_px * p.x() / p.z();
      const double v = camera.principal_v() + camera.focal_px * p.y() / p.z();
      const double d = camera.disparity_at_depth(p.z());
      if (u < columns.first || u > columns.last || v < 0.0 || v > camera.height - 1) continue;
      if (d < min_disparity || d > max_disparity) continue;
      in_view[static_cast<std::size_t>(row * geometry.cols + col)] = 1;
    }
  }
  return in_view;
}

grid::MeasurementGrid obstacle_grid(const ElevationMap& map, const StereoCamera& camera, const StereoConfig& config,
                                    const std::vector<std::uint8_t>& in_view) {
  const grid::GridGeometry& g = map.geometry;
  if (in_view.size() != static_cast<std::size_t>(g.cell_count())) {
    throw StereoError("stereo: the field-of-view mask has " + std::to_string(in_view.size()) +
                      " cells, the grid " + std::to_string(g.cell_count()));
  }
  grid::MeasurementGrid measurement(g);
  measurement.in_view = in_view;
  for (int row = 0; row < g.rows; ++row) {
    const std::uint32_t needed = obstacle_count_threshold(g.row_centre_z(row), camera, g, config);
    const std::size_t begin = static_cast<std::size_t>(row) * static_cast<std::size_t>(g.cols);
    for (std::size_t i = begin; i < begin + static_cast<std::size_t>(g.cols); ++i) {
      measurement.occupied[i] = map.obstacle_count[i] >= needed ? 1 : 0;
    }
  }
  return measurement;
}

}  // namespace pgt::stereo
