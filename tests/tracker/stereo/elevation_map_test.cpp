#include "tracker/stereo/elevation_map.h"

#include <cmath>

#include <gtest/gtest.h>

#include "tests/tracker/stereo/test_worlds.h"
#include "tracker/stereo/camera_model.h"
#include "tracker/stereo/front_end.h"

namespace pgt::stereo {
namespace {

using testing::default_camera;

TEST(ElevationMap, DensityThresholdFollowsTheVerticalSurfaceModel) {
  const StereoCamera camera = default_camera();
  const grid::GridGeometry g;
  const StereoConfig config;
  // At 10 m: 6 columns x 30 rows, σ_z = 100 · 0.25 / 180 m, share erf(0.1 / (2√2 σ_z)).
  const double sigma_z = 100.0 * 0.25 / 180.0;
  EXPECT_NEAR(expected_vertical_surface_count(10.0, camera, g, config),
              6.0 * 30.0 * std::erf(0.1 / (2.0 * std::sqrt(2.0) * sigma_z)), 1e-9);
  std::uint32_t previous = obstacle_count_threshold(3.0, camera, g, config);
  for (double z = 3.5; z < 40.0; z += 0.5) {
    const std::uint32_t needed = obstacle_count_threshold(z, camera, g, config);
    EXPECT_LE(needed, previous) << "farther cells must not need more points, z = " << z;
    EXPECT_GE(needed, static_cast<std::uint32_t>(config.min_points_per_cell));
    previous = needed;
  }
  EXPECT_EQ(obstacle_count_threshold(39.95, camera, g, config), 3u);
}

TEST(FieldOfView, NearLimitSidesAndRange) {
  StereoCamera camera = default_camera();
  camera.max_range_m = 30.0;
  const grid::GridGeometry g;
  const StereoConfig config;
  // Bottom row 479 is 239.5 px below the axis: the road shows from 1.3 / (239.5 / 600) m.
  EXPECT_NEAR(ground_visible_from_m(camera), 1.3 * 600.0 / 239.5, 1e-9);
  const auto in_view = field_of_view(camera, g, config);
  auto at = [&](double x, double z) { return in_view[static_cast<std::size_t>(*g.cell_of(x, z))]; };
  EXPECT_EQ(at(0.05, 3.05), 0) << "nearer than the road's first image row";
  EXPECT_EQ(at(0.05, 3.45), 1);
  EXPECT_EQ(at(0.05, 29.95), 1);
  EXPECT_EQ(at(0.05, 30.05), 0) << "beyond max_range_m";
  EXPECT_EQ(at(5.0, 6.0), 0) << "right of the image";
  EXPECT_EQ(at(5.0, 12.0), 1);
  // Left border: SGBM leaves min_disparity + num_disparities − 1 (+ half a block) columns
  // unmatched, so the left limit lies at u = 65, x = (65 − 319.5) z / f.
  EXPECT_EQ(at(-4.35, 10.05), 0);
  EXPECT_EQ(at(-4.15, 10.05), 1);
}

// The ideal sensor gives exactly the obstacle cells of the rendered geometry: the test bins
// the ray caster's own hit points (not the depth image) with the documented threshold.
TEST(IdealSensor, GivesExactlyTheCellsOfTheRenderedDepth) {
  const StereoCamera camera = default_camera();
  const grid::GridGeometry g;
  StereoConfig config;
  config.sensor = Sensor::kIdeal;
  StereoFrontEnd front_end(camera, config, g);
  const auto& frame = testing::street_frame();
  const FrameResult result = front_end.process(SensorImages{{}, {}, frame.depth});

  std::vector<std::uint32_t> counts(static_cast<std::size_t>(g.cell_count()), 0);
  for (int v = 0; v < camera.height; ++v) {
    for (int u = 0; u < camera.width; ++u) {
      const cv::Vec3f p = frame.hit.at<cv::Vec3f>(v, u);
      if (!std::isfinite(p[2]) || p[2] > camera.max_range_m) continue;
      const auto cell = g.cell_of(p[0], p[2]);
      if (cell && p[1] >= config.min_obstacle_height_m && p[1] <= config.max_obstacle_height_m) ++counts[*cell];
    }
  }
  int expected_cells = 0, mismatches = 0;
  for (int row = 0; row < g.rows; ++row) {
    const std::uint32_t needed = obstacle_count_threshold(g.row_centre_z(row), camera, g, config);
    for (int col = 0; col < g.cols; ++col) {
      const auto i = static_cast<std::size_t>(row * g.cols + col);
      const bool expected = counts[i] >= needed;
      expected_cells += expected;
      mismatches += expected != (result.grid.occupied[i] != 0);
    }
  }
  EXPECT_GT(expected_cells, 60);
  EXPECT_EQ(mismatches, 0);
  // Nothing from the slab (0.15 m high) or the overhanging sign (3.3–4 m up).
  for (int row = 0; row < g.rows; ++row) {
    for (int col = 0; col < g.cols; ++col) {
      const double x = g.col_centre_x(col), z = g.row_centre_z(row);
      if (result.grid.is_occupied(row, col)) {
        EXPECT_FALSE(x > 3.0 && x < 4.1 && z > 8.0 && z < 9.1) << "slab cell " << row << "," << col;
        EXPECT_FALSE(x > -4.1 && x < -2.5 && z > 13.0 && z < 14.1) << "sign cell " << row << "," << col;
      }
    }
  }
  // The box at 10.05 m fills its front row (row 100) across its width.
  for (double x = -1.0; x < 1.0; x += 0.1) EXPECT_TRUE(result.grid.occupied[*g.cell_of(x, 10.1)]) << x;
}

TEST(ElevationMap, HeightsAreAboveTheFittedRoad) {
  const StereoCamera nominal = default_camera();
  const PointCloud cloud = points_from_depth(testing::pitched_frame().depth, nominal, 0.0, 1);
  const StereoConfig config;
  const RoadPlane road = fit_road(cloud, config);
  const grid::GridGeometry g;
  const ElevationMap map = build_elevation_map(cloud, road, g, config);
  // The box of the pitched frame (1.6 m tall) ends at z = 14.05: its top is 1.6 m above the
  // true road, however wrong the nominal rig; the road beside it stays near 0.
  float box_top = -1.0f;
  for (int col = 60; col < 68; ++col) {
    for (int row = 119; row < 140; ++row) box_top = std::max(box_top, map.max_height_m[row * g.cols + col]);
  }
  EXPECT_NEAR(box_top, 1.6f, 0.02f);
  EXPECT_NEAR(map.max_height_m[*g.cell_of(4.0, 8.0)], 0.0f, 0.02f);
  EXPECT_EQ(map.obstacle_count[*g.cell_of(4.0, 8.0)], 0u);
  EXPECT_TRUE(std::isinf(map.max_height_m[*g.cell_of(0.0, 1.0)])) << "a cell without points";
}

}  // namespace
}  // namespace pgt::stereo
