#include "tracker/reconstruction/labelling.h"

#include <gtest/gtest.h>

namespace pgt::recon {
namespace {

MotionSignature moving(float orientation, float speed) { return {CellMotion::kMoving, orientation, speed}; }
const MotionSignature kStatic{CellMotion::kStatic, 0.0f, 0.0f};
const MotionSignature kUnknown{CellMotion::kUnknown, 0.0f, 0.0f};

TEST(MayJoin, NeitherMovingJoinsOnVicinity) {  // Fig. 7 case (a)
  const ReconstructionConfig c;
  EXPECT_TRUE(may_join(kStatic, kStatic, c));
  EXPECT_TRUE(may_join(kStatic, kUnknown, c));
  EXPECT_TRUE(may_join(kUnknown, kStatic, c));
  EXPECT_TRUE(may_join(kUnknown, kUnknown, c));
}

TEST(MayJoin, OneSideMovingJoinsOnlyMissingInformation) {  // case (b)
  ReconstructionConfig c;
  EXPECT_TRUE(may_join(moving(90, 5), kUnknown, c));
  EXPECT_TRUE(may_join(kUnknown, moving(90, 5), c));
  EXPECT_FALSE(may_join(moving(90, 5), kStatic, c));
  EXPECT_FALSE(may_join(kStatic, moving(90, 5), c));
  c.join_static_with_moving = true;
  c.join_unknown_with_moving = false;
  EXPECT_TRUE(may_join(moving(90, 5), kStatic, c));
  EXPECT_TRUE(may_join(kStatic, moving(90, 5), c));
  EXPECT_FALSE(may_join(moving(90, 5), kUnknown, c));
  EXPECT_FALSE(may_join(kUnknown, moving(90, 5), c));
}

TEST(MayJoin, BothMovingNeedAgreementInOrientationAndMagnitude) {  // case (c)
  const ReconstructionConfig c;
  EXPECT_TRUE(may_join(moving(90, 5), moving(119, 5), c));
  EXPECT_FALSE(may_join(moving(90, 5), moving(121, 5), c));
  EXPECT_TRUE(may_join(moving(350, 5), moving(15, 5), c));  // 25° across 0°/360°
  EXPECT_TRUE(may_join(moving(90, 10), moving(90, 7.5f), c));   // 25% of the larger
  EXPECT_FALSE(may_join(moving(90, 10), moving(90, 6.5f), c));  // 35%
  EXPECT_FALSE(may_join(moving(0, 1.4f), moving(180, 1.4f), c));
}

TEST(MayJoin, WithoutMotionEverythingJoins) {
  ReconstructionConfig c;
  c.use_motion = false;
  EXPECT_TRUE(may_join(moving(0, 1.4f), moving(180, 1.4f), c));
  EXPECT_TRUE(may_join(moving(0, 1.4f), kStatic, c));
}

TEST(AreNeighbours, NeedIndexVicinityAndDepthCoherency) {
  ReconstructionConfig c;
  PolarCell a, b;
  a.sector = 10; a.ring = 100; a.mean_range_m = 7.0f;
  b.sector = 12; b.ring = 102; b.mean_range_m = 7.3f;
  EXPECT_TRUE(are_neighbours(a, b, c));  // grid distance 2 < 3
  b.sector = 13;
  EXPECT_FALSE(are_neighbours(a, b, c));
  b.sector = 12;
  c.neighbour_reach_cells = 6;
  b.ring = 106;
  b.mean_range_m = 7.6f;  // gap 0.6 m > max(0.5, 0.03 * 7)
  EXPECT_FALSE(are_neighbours(a, b, c));
  c.max_depth_gap_m = 0.7f;
  EXPECT_TRUE(are_neighbours(a, b, c));
}

// A row of cells along one ring; motions chosen per cell.
PolarGrid row_of_cells(const std::vector<MotionSignature>& motions) {
  PolarGrid g;
  g.geometry = PolarGridGeometry::from_config(ReconstructionConfig{});
  g.cell_lookup.assign(static_cast<std::size_t>(g.geometry.cell_count()), -1);
  const int rings = g.geometry.ring_count();
  for (std::size_t i = 0; i < motions.size(); ++i) {
    PolarCell cell;
    cell.sector = 50 + static_cast<int>(i);
    cell.ring = 100;
    cell.cell = cell.sector * rings + cell.ring;
    cell.point_count = 10;
    cell.moving_points = motions[i].motion == CellMotion::kMoving ? 10 : 0;
    cell.static_points = motions[i].motion == CellMotion::kStatic ? 10 : 0;
    cell.mean_range_m = 7.2f;
    cell.motion = motions[i].motion;
    cell.orientation_deg = motions[i].orientation_deg;
    cell.speed_mps = motions[i].speed_mps;
    g.cell_lookup[static_cast<std::size_t>(cell.cell)] = static_cast<int>(g.cells.size());
    g.cells.push_back(cell);
  }
  return g;
}

TEST(LabelCells, SplitsOpposedMotionsAndKeepsUnknownFringe) {
  // unknown, right, right, left, left, static
  const PolarGrid g = row_of_cells({kUnknown, moving(0, 1.4f), moving(5, 1.5f), moving(180, 1.4f),
                                    moving(178, 1.3f), kStatic});
  ReconstructionConfig c;
  const Labelling l = label_cells(g, c);
  EXPECT_EQ(l.obstacle_count, 3);
  EXPECT_EQ(l.cell_label[0], l.cell_label[1]);  // the fringe without information joins
  EXPECT_EQ(l.cell_label[1], l.cell_label[2]);
  EXPECT_NE(l.cell_label[2], l.cell_label[3]);
  EXPECT_EQ(l.cell_label[3], l.cell_label[4]);
  EXPECT_NE(l.cell_label[4], l.cell_label[5]);  // a measured static cell is another object

  c.use_motion = false;
  const Labelling vicinity = label_cells(g, c);
  EXPECT_EQ(vicinity.obstacle_count, 1);
}

TEST(LabelCells, SignatureIsUpdatedAsCellsJoin) {
  // Orientation drifts by 16° per cell: every pair of neighbours agrees (< 30°), but the
  // obstacle's running mean after 0°, 16°, 32° is 16°, and 48° is 32° away from it.
  const PolarGrid g = row_of_cells({moving(0, 5), moving(16, 5), moving(32, 5), moving(48, 5), moving(64, 5)});
  const Labelling l = label_cells(g, ReconstructionConfig{});
  EXPECT_EQ(l.obstacle_count, 2);
  EXPECT_EQ(l.cell_label[0], l.cell_label[1]);
  EXPECT_EQ(l.cell_label[1], l.cell_label[2]);
  EXPECT_NE(l.cell_label[2], l.cell_label[3]);
  EXPECT_EQ(l.cell_label[3], l.cell_label[4]);
}

}  // namespace
}  // namespace pgt::recon
