#include "tracker/reconstruction/augmented_point.h"

#include <gtest/gtest.h>

#include "tests/tracker/reconstruction/scene.h"

namespace pgt::recon {
namespace {

TEST(OrientationDeg, FollowsTheBenchConvention) {
  EXPECT_NEAR(orientation_deg(1.0f, 0.0f), 0.0f, 1e-4f);
  EXPECT_NEAR(orientation_deg(0.0f, 1.0f), 90.0f, 1e-4f);
  EXPECT_NEAR(orientation_deg(-1.0f, 0.0f), 180.0f, 1e-4f);
  EXPECT_NEAR(orientation_deg(0.0f, -1.0f), 270.0f, 1e-4f);
  EXPECT_NEAR(orientation_deg(-1.0f, 1.0f), 135.0f, 1e-4f);
}

TEST(AugmentPoints, TakesTheVelocityOfTheTrackingCell) {
  grid::CellEstimates cells = test::empty_cells();
  const std::vector<Eigen::Vector3f> moving{{1.05f, 1.0f, 10.05f}};
  const std::vector<Eigen::Vector3f> still{{-1.05f, 1.0f, 10.05f}};
  test::paint_velocity(cells, moving, 0.0f, -3.0f);
  test::paint_velocity(cells, still, 0.2f, 0.1f);  // slower than static_speed_mps

  const std::vector<Eigen::Vector3f> input{
      {1.05f, 1.0f, 10.05f},   // moving cell
      {1.05f, 0.05f, 10.05f},  // road point: dropped
      {-1.05f, 1.0f, 10.05f},  // static cell
      {0.0f, 1.0f, 20.0f},     // cell without velocity
      {9.0f, 1.0f, 20.0f},     // outside the tracking grid
      {0.0f, 3.5f, 20.0f},     // above max_height_m: dropped
  };
  ReconstructionConfig config;
  const auto out = augment_points(input, cells, config);
  ASSERT_EQ(out.size(), 4u);
  EXPECT_EQ(out[0].source_index, 0);
  EXPECT_EQ(out[0].motion, MotionState::kMoving);
  EXPECT_NEAR(out[0].speed_mps, 3.0f, 1e-5f);
  EXPECT_NEAR(out[0].orientation_deg, 270.0f, 1e-3f);  // approaching
  EXPECT_EQ(out[1].source_index, 2);
  EXPECT_EQ(out[1].motion, MotionState::kStatic);
  EXPECT_EQ(out[2].motion, MotionState::kUnknown);
  EXPECT_EQ(out[3].source_index, 4);
  EXPECT_EQ(out[3].motion, MotionState::kUnknown);

  // With the 2-sigma flag required, a fast cell the tracker calls static is static.
  cells.dynamic[static_cast<std::size_t>(*cells.geometry.cell_of(1.05, 10.05))] = 0;
  config.require_dynamic_flag = true;
  EXPECT_EQ(augment_points(input, cells, config)[0].motion, MotionState::kStatic);
}

TEST(AugmentPoints, EmptyEstimatesGiveUnknownMotion) {
  const grid::CellEstimates never_resized;
  const auto out = augment_points({{0.0f, 1.0f, 5.0f}}, never_resized, ReconstructionConfig{});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].motion, MotionState::kUnknown);
}

}  // namespace
}  // namespace pgt::recon
