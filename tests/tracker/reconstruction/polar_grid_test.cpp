#include "tracker/reconstruction/polar_grid.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace pgt::recon {
namespace {

AugmentedPoint point_at(float x, float y, float z, MotionState motion, float orientation = 0.0f,
                        float speed = 0.0f) {
  AugmentedPoint p;
  p.position = Eigen::Vector3f(x, y, z);
  p.motion = motion;
  p.orientation_deg = orientation;
  p.speed_mps = speed;
  return p;
}

TEST(PolarGridGeometry, CellSizeGrowsInProportionToRange) {
  const PolarGridGeometry g = PolarGridGeometry::from_config(ReconstructionConfig{});
  // Fig. 5c: width and depth of a cell over its range are the same at 5 m and at 30 m.
  for (const float range : {5.0f, 30.0f}) {
    const auto cell = g.cell_of(0.0f, range);
    ASSERT_TRUE(cell.has_value());
    const auto c = g.cell_corners_xz(*cell);
    const float r0 = c[0].norm();
    const float depth = c[3].norm() - r0;
    const float width = (c[1] - c[0]).norm();
    EXPECT_NEAR(depth / r0, 0.02f, 1e-4f);
    EXPECT_NEAR(width / r0, 2.0f * std::sin(0.5f * 1.0f * 3.14159265f / 180.0f), 1e-4f);
  }
}

TEST(PolarGridGeometry, PointLiesInsideItsCell) {
  const PolarGridGeometry g = PolarGridGeometry::from_config(ReconstructionConfig{});
  for (const Eigen::Vector2f& p : {Eigen::Vector2f(-3.2f, 7.7f), Eigen::Vector2f(1.05f, 22.4f), Eigen::Vector2f(0.0f, 1.5f)}) {
    const auto cell = g.cell_of(p.x(), p.y());
    ASSERT_TRUE(cell.has_value());
    const auto c = g.cell_corners_xz(*cell);
    const float a = std::atan2(p.x(), p.y());
    EXPECT_GE(p.norm(), c[0].norm() - 1e-4f);
    EXPECT_LE(p.norm(), c[3].norm() + 1e-4f);
    EXPECT_GE(a, std::atan2(c[0].x(), c[0].y()) - 1e-5f);
    EXPECT_LE(a, std::atan2(c[1].x(), c[1].y()) + 1e-5f);
  }
  EXPECT_FALSE(g.cell_of(0.0f, 0.5f).has_value());   // nearer than the minimum range
  EXPECT_FALSE(g.cell_of(0.0f, 61.0f).has_value());  // beyond the maximum
  EXPECT_FALSE(g.cell_of(-5.0f, 1.0f).has_value());  // outside the field of view
}

TEST(PolarBinner, MatchesTheClosedFormCellOf) {
  // The fast binning (tan table, one log) against atan2 + log: they may differ only for
  // points within float round-off of a cell edge.
  for (const float step : {1.0f, 0.7f, 2.5f}) {
    ReconstructionConfig config;
    config.polar_angle_step_deg = step;
    config.polar_half_fov_deg = 50.0f;
    const PolarGridGeometry g = PolarGridGeometry::from_config(config);
    const PolarBinner binner(g);
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> x(-40.0f, 40.0f), z(-2.0f, 70.0f);
    int disagreements = 0;
    for (int i = 0; i < 100000; ++i) {
      const float px = x(rng), pz = z(rng);
      float range = 0.0f;
      const int fast = binner.cell_of(px, pz, range);
      const auto slow = g.cell_of(px, pz);
      EXPECT_NEAR(range, std::hypot(px, pz), 1e-4f);
      if (fast == (slow ? *slow : -1)) continue;
      ++disagreements;
      const float az = std::atan2(px, pz) * 57.2957795f;
      const float sector_pos = (az + g.half_fov_deg) / g.angle_step_deg;
      const float ring_pos = std::log(range / g.min_range_m) / std::log1p(g.range_cell_fraction);
      const float to_edge = std::min(std::fabs(sector_pos - std::round(sector_pos)),
                                     std::fabs(ring_pos - std::round(ring_pos)));
      EXPECT_LT(to_edge, 1e-3f) << px << ", " << pz;
    }
    EXPECT_LT(disagreements, 20);
  }
}

TEST(PolarGrid, CellMotionComesFromTheHistogramPeakOfItsPoints) {
  ReconstructionConfig config;
  std::vector<AugmentedPoint> pts;
  // Cell A at (0, 10): three moving points (two at ~90°, one at 300°) and one static.
  pts.push_back(point_at(0.01f, 1.0f, 10.01f, MotionState::kMoving, 88.0f, 5.0f));
  pts.push_back(point_at(0.02f, 1.1f, 10.02f, MotionState::kMoving, 92.0f, 7.0f));
  pts.push_back(point_at(0.03f, 1.2f, 10.03f, MotionState::kMoving, 300.0f, 1.0f));
  pts.push_back(point_at(0.02f, 1.3f, 10.04f, MotionState::kStatic));
  // Cell B at (-2, 10): static points and one without information.
  pts.push_back(point_at(-2.0f, 1.0f, 10.0f, MotionState::kStatic));
  pts.push_back(point_at(-2.0f, 1.2f, 10.0f, MotionState::kStatic));
  pts.push_back(point_at(-2.0f, 1.4f, 10.0f, MotionState::kUnknown));
  // Cell C at (2, 10): no information; cell D at (4, 10): a lone point (noise).
  pts.push_back(point_at(2.0f, 1.0f, 10.0f, MotionState::kUnknown));
  pts.push_back(point_at(2.0f, 1.2f, 10.0f, MotionState::kStatic));
  pts.push_back(point_at(4.0f, 1.2f, 10.0f, MotionState::kMoving, 0.0f, 3.0f));

  const PolarGrid grid = build_polar_grid(pts, config);
  ASSERT_EQ(grid.cells.size(), 3u);  // D has fewer than min_points_per_cell
  const auto cell_at = [&](float x, float z) -> const PolarCell& {
    const int i = grid.cell_lookup[static_cast<std::size_t>(*grid.geometry.cell_of(x, z))];
    EXPECT_GE(i, 0);
    return grid.cells[static_cast<std::size_t>(i)];
  };
  const PolarCell& a = cell_at(0.0f, 10.0f);
  EXPECT_EQ(a.motion, CellMotion::kMoving);
  EXPECT_EQ(a.point_count, 4);
  EXPECT_EQ(a.moving_points, 3);
  EXPECT_NEAR(a.orientation_deg, 90.0f, 1e-3f);
  EXPECT_NEAR(a.speed_mps, 6.0f, 1e-4f);
  EXPECT_NEAR(a.mean_range_m, 10.03f, 0.02f);
  EXPECT_EQ(cell_at(-2.0f, 10.0f).motion, CellMotion::kStatic);
  EXPECT_EQ(cell_at(2.0f, 10.0f).motion, CellMotion::kStatic);  // ties go to the measurement
  // Every point of an occupied cell is listed under it.
  int listed = 0;
  for (const PolarCell& c : grid.cells) listed += c.point_count;
  EXPECT_EQ(listed, 9);
}

}  // namespace
}  // namespace pgt::recon
