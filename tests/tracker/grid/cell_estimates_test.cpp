#include "tracker/grid/cell_estimates.h"

#include <gtest/gtest.h>

namespace pgt::grid {
namespace {

TEST(GridGeometry, PaperDefaults) {
  const GridGeometry g;
  EXPECT_EQ(g.cell_count(), 400 * 128);
  EXPECT_DOUBLE_EQ(g.z_max_m(), 40.0);
  EXPECT_DOUBLE_EQ(g.x_max_m(), 6.4);
  EXPECT_EQ(g.cell_of(-6.4, 0.0), 0);
  EXPECT_EQ(g.cell_of(0.05, 39.95), 399 * 128 + 64);
  EXPECT_FALSE(g.cell_of(6.4, 1.0).has_value());
  EXPECT_FALSE(g.cell_of(0.0, -0.01).has_value());
}

TEST(CellEstimates, ResizeClearsEveryField) {
  CellEstimates e;
  GridGeometry g;
  g.rows = 3;
  g.cols = 2;
  e.resize(g);
  EXPECT_EQ(e.occupancy.size(), 6u);
  EXPECT_EQ(e.label.size(), 6u);
  EXPECT_EQ(e.label[5], SpeedLabel::kFree);
}

}  // namespace
}  // namespace pgt::grid
