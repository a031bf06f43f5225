#include "evaluation/metrics/footprint_truth.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace pgt::eval {
namespace {

sim::Actor box(int key, double x, double z, double heading_rad, double length, double width) {
  sim::Actor a;
  a.key = key;
  a.centre_ego = {x, z};
  a.heading_ego_rad = heading_rad;
  a.length_m = length;
  a.width_m = width;
  return a;
}

long count(const std::vector<int>& cells, int key) { return std::count(cells.begin(), cells.end(), key); }

TEST(FootprintTruth, AxisAlignedBoxesCoverTheCellsWhoseCentresTheyHold) {
  const grid::GridGeometry g;  // 0.1 m cells, x -6.4..6.4, z 0..40: centres at .05
  // Driving away (90°), 4 x 2 m at (0, 10): x -1..1 (20 centres), z 8..12 (40 centres).
  const sim::Actor away = box(3, 0.0, 10.0, M_PI / 2, 4.0, 2.0);
  const auto cells = footprint_cells({away}, {3}, g);
  EXPECT_EQ(count(cells, 3), 20 * 40);
  EXPECT_EQ(cells[static_cast<std::size_t>(80 * g.cols + 54)], 3);   // x -0.95, z 8.05
  EXPECT_EQ(cells[static_cast<std::size_t>(79 * g.cols + 54)], 0);   // z 7.95
  EXPECT_EQ(cells[static_cast<std::size_t>(80 * g.cols + 53)], 0);   // x -1.05
  // Crossing (0°) at the grid's right edge: x 4..8 of which 4.05..6.35 (24 centres) in the grid.
  const sim::Actor edge = box(4, 6.0, 20.0, 0.0, 4.0, 2.0);
  EXPECT_EQ(count(footprint_cells({edge}, {4}, g), 4), 24 * 20);
}

TEST(FootprintTruth, OnlySeenActorsAndTheFirstOfOverlappingOnes) {
  const grid::GridGeometry g;
  const sim::Actor a = box(1, 0.0, 10.0, 0.0, 2.0, 2.0), b = box(2, 1.0, 10.0, 0.0, 2.0, 2.0);
  const auto both = footprint_cells({a, b}, {1, 2}, g);
  EXPECT_EQ(count(both, 1), 400);
  EXPECT_EQ(count(both, 2), 200);  // its left half lies under actor 1
  EXPECT_EQ(count(footprint_cells({a, b}, {2}, g), 1), 0);
  EXPECT_EQ(count(footprint_cells({a, b}, {}, g), 0), g.cell_count());
}

TEST(FootprintTruth, RotatedBoxesUseTheirOwnAxes) {
  // A 4 x 2 m car heading 135° (moving left and away) at (0, 10).
  const sim::Actor car = box(5, 0.0, 10.0, 3 * M_PI / 4, 4.0, 2.0);
  const double c = std::cos(3 * M_PI / 4), s = std::sin(3 * M_PI / 4);
  EXPECT_TRUE(inside_footprint(car, 1.99 * c, 10 + 1.99 * s));     // near the front bumper
  EXPECT_FALSE(inside_footprint(car, 2.01 * c, 10 + 2.01 * s));
  EXPECT_TRUE(inside_footprint(car, -0.99 * s, 10 + 0.99 * c));    // near the right side
  EXPECT_FALSE(inside_footprint(car, -1.01 * s, 10 + 1.01 * c));
  EXPECT_FALSE(inside_footprint(car, 1.5, 11.5));                  // off the box's corner
  // The grid is symmetric about x = 0: the mirror image (45°) covers as many cells, the same box
  // turned round (315°) the same ones; about its 8 m^2 in 0.01 m^2 cells.
  const grid::GridGeometry g;
  const auto cells = footprint_cells({car}, {5}, g);
  const long n = count(cells, 5);
  EXPECT_EQ(count(footprint_cells({box(5, 0.0, 10.0, M_PI / 4, 4.0, 2.0)}, {5}, g), 5), n);
  EXPECT_EQ(footprint_cells({box(5, 0.0, 10.0, 7 * M_PI / 4, 4.0, 2.0)}, {5}, g), cells);
  EXPECT_NEAR(static_cast<double>(n), 800.0, 40.0);
}

}  // namespace
}  // namespace pgt::eval
