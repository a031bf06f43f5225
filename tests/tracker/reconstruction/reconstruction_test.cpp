// End-to-end reconstruction on analytical scenes (section VIII, tests of section IX.B).
#include "tracker/reconstruction/reconstruction.h"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "tests/tracker/reconstruction/scene.h"

namespace pgt::recon {
namespace {

using test::Box;

class ReconstructionScene : public ::testing::Test {
 protected:
  std::mt19937 rng{20110};  // fixed seed: repeatable noise
  grid::CellEstimates cells = test::empty_cells();
  std::vector<Eigen::Vector3f> points;
  ReconstructionConfig config;

  // Adds a box seen by stereo, its tracking cells moving with (vx, vz).
  std::vector<Eigen::Vector3f> add(const Box& box, float vx, float vz, bool has_velocity = true,
                                   float orientation_noise_deg = 0.0f, float speed_noise_mps = 0.0f) {
    auto pts = test::visible_face_points(box, 0.04f, 0.02f, rng);
    test::paint_velocity(cells, pts, vx, vz, has_velocity, orientation_noise_deg, speed_noise_mps, &rng);
    test::append(points, pts);
    return pts;
  }
  ReconstructionResult run() const { return reconstruct(augment_points(points, cells, config), config); }
};

const Cuboid* nearest(const ReconstructionResult& r, Eigen::Vector2f xz) {
  const Cuboid* best = nullptr;
  for (const Cuboid& c : r.objects)
    if (best == nullptr || (c.centre_xz - xz).norm() < (best->centre_xz - xz).norm()) best = &c;
  return best;
}

TEST_F(ReconstructionScene, TwoPedestriansPassingAreSeparatedOnlyWithMotion) {
  // Fig. 13-14: centres 0.6 m apart (0.1 m gap between 0.5 m wide bodies), opposite motion.
  add({{-0.3f, 8.0f}, 0.0f, 0.5f, 0.35f, 1.75f}, 1.4f, 0.0f);
  add({{0.3f, 8.0f}, 0.0f, 0.5f, 0.35f, 1.7f}, -1.3f, 0.0f);

  const ReconstructionResult with_motion = run();
  ASSERT_EQ(with_motion.objects.size(), 2u);
  const Cuboid* left = nearest(with_motion, {-0.3f, 8.0f});
  const Cuboid* right = nearest(with_motion, {0.3f, 8.0f});
  ASSERT_NE(left, right);
  EXPECT_TRUE(left->has_motion);
  EXPECT_TRUE(right->has_motion);
  EXPECT_LT(angle_difference_deg(left->orientation_deg, 0.0f), 3.0f);
  EXPECT_LT(angle_difference_deg(right->orientation_deg, 180.0f), 3.0f);
  EXPECT_NEAR(left->speed_mps, 1.4f, 0.05f);
  EXPECT_NEAR(right->speed_mps, 1.3f, 0.05f);
  EXPECT_LT(left->centre_xz.x(), -0.1f);
  EXPECT_GT(right->centre_xz.x(), 0.1f);
  EXPECT_NEAR(left->top_y, 1.75f, 0.05f);

  config.use_motion = false;
  const ReconstructionResult vicinity = run();
  ASSERT_EQ(vicinity.objects.size(), 1u);
  // Merged: within its bounds both motions vote and neither peak is clear.
  EXPECT_FALSE(vicinity.objects[0].has_motion);
  ASSERT_EQ(vicinity.objects[0].motion_peaks.size(), 2u);
  EXPECT_LT(angle_difference_deg(vicinity.objects[0].motion_peaks[0].orientation_deg,
                                 vicinity.objects[0].motion_peaks[1].orientation_deg + 180.0f), 3.0f);
  EXPECT_EQ(vicinity.objects[0].source, OrientationSource::kGeometry);
}

TEST_F(ReconstructionScene, VehicleCrossingAt135Degrees) {
  // Fig. 15-16: long axis and motion along 135° (moving left and away), 8 m/s, with
  // ±3° and ±0.3 m/s per-cell velocity noise and 2 cm point noise.
  const float v = 8.0f;
  const float a = 135.0f * test::kPi / 180.0f;
  add({{1.5f, 12.0f}, 135.0f, 4.5f, 1.8f, 1.5f}, v * std::cos(a), v * std::sin(a), true, 3.0f, 0.3f);

  const ReconstructionResult r = run();
  ASSERT_EQ(r.objects.size(), 1u);
  const Cuboid& c = r.objects[0];
  EXPECT_TRUE(c.has_motion);
  EXPECT_TRUE(c.motion_orientation_valid);
  EXPECT_EQ(c.source, OrientationSource::kMotion);
  EXPECT_LT(angle_difference_deg(c.motion_orientation_deg, 135.0f), 1.0f);
  EXPECT_FLOAT_EQ(c.orientation_deg, c.motion_orientation_deg);
  const float geometry_error = angle_difference_deg(2.0f * c.geometry_orientation_deg, 270.0f) / 2.0f;  // mod 180
  EXPECT_LT(geometry_error, 5.0f);
  EXPECT_NEAR(c.speed_mps, v, 0.2f);
  // The box follows the motion axis: the full length is visible along it (both ends seen).
  EXPECT_NEAR(c.length_m, 4.5f, 0.15f);
  EXPECT_LE(c.width_m, 2.0f);
  EXPECT_NEAR(c.top_y, 1.5f, 0.05f);
}

TEST_F(ReconstructionScene, MotionHistogramWrapsAroundZero) {
  // A vehicle moving right (0°) with ±4° noise: cell votes fall both sides of 0°/360°.
  add({{-1.0f, 10.0f}, 0.0f, 4.5f, 1.8f, 1.5f}, 6.0f, 0.0f, true, 4.0f, 0.0f);
  const ReconstructionResult r = run();
  ASSERT_EQ(r.objects.size(), 1u);
  EXPECT_TRUE(r.objects[0].has_motion);
  EXPECT_LT(angle_difference_deg(r.objects[0].orientation_deg, 0.0f), 1.5f);
  EXPECT_GT(r.objects[0].motion_peak_weight, 0.9f * r.objects[0].motion_votes);  // one peak, not two
}

TEST_F(ReconstructionScene, StaticBoxGetsGeometryOrientationAndNoSpeed) {
  add({{-2.0f, 9.0f}, 60.0f, 4.2f, 1.8f, 1.5f}, 0.1f, 0.05f);  // measured, below static_speed_mps
  const ReconstructionResult r = run();
  ASSERT_EQ(r.objects.size(), 1u);
  const Cuboid& c = r.objects[0];
  EXPECT_FALSE(c.has_motion);
  EXPECT_FALSE(c.motion_orientation_valid);
  EXPECT_EQ(c.source, OrientationSource::kGeometry);
  EXPECT_FLOAT_EQ(c.speed_mps, 0.0f);
  EXPECT_FLOAT_EQ(c.motion_votes, 0.0f);
  EXPECT_FLOAT_EQ(c.orientation_deg, c.geometry_orientation_deg);
  EXPECT_LT(std::fabs(c.geometry_orientation_deg - 60.0f), 5.0f);
  EXPECT_NEAR(c.length_m, 4.2f, 0.15f);
}

TEST_F(ReconstructionScene, EmptyInputGivesNoObjects) {
  EXPECT_TRUE(run().objects.empty());
  // Road points only: all below min_height_m.
  for (float z = 2.0f; z < 30.0f; z += 0.1f) points.emplace_back(0.5f, 0.03f, z);
  const ReconstructionResult r = run();
  EXPECT_TRUE(r.objects.empty());
  EXPECT_TRUE(r.polar_grid.cells.empty());
}

TEST_F(ReconstructionScene, MovingObjectKeepsItsCellsWithoutVelocity) {
  // Fig. 7 case (b): the left 0.6 m of a vehicle's rear has no velocity (young particles).
  const Box car{{0.0f, 10.0f}, 90.0f, 4.5f, 1.8f, 1.5f};
  const auto pts = test::visible_face_points(car, 0.04f, 0.02f, rng);
  std::vector<Eigen::Vector3f> known, fringe;
  for (const auto& p : pts) (p.x() < -0.3f ? fringe : known).push_back(p);
  test::paint_velocity(cells, known, 0.0f, 7.0f);
  test::paint_velocity(cells, fringe, 0.0f, 0.0f, false);
  test::append(points, pts);

  const ReconstructionResult r = run();
  ASSERT_EQ(r.objects.size(), 1u);
  EXPECT_TRUE(r.objects[0].has_motion);
  EXPECT_LT(angle_difference_deg(r.objects[0].orientation_deg, 90.0f), 1.0f);
  EXPECT_NEAR(r.objects[0].width_m, 1.8f, 0.1f);  // the fringe is part of the box

  config.join_unknown_with_moving = false;
  EXPECT_EQ(run().objects.size(), 2u);
}

TEST_F(ReconstructionScene, WalkerBesideAStandingPedestrianStaysApart) {
  // Fig. 7 case (b): a measured static cell does not join a moving obstacle by default.
  add({{-0.3f, 7.0f}, 0.0f, 0.5f, 0.35f, 1.75f}, 0.0f, 0.0f);  // standing: has velocity 0
  add({{0.3f, 7.0f}, 0.0f, 0.5f, 0.35f, 1.7f}, 0.0f, -1.4f);   // walking towards the camera
  const ReconstructionResult r = run();
  ASSERT_EQ(r.objects.size(), 2u);
  const Cuboid* standing = nearest(r, {-0.3f, 7.0f});
  const Cuboid* walking = nearest(r, {0.3f, 7.0f});
  EXPECT_FALSE(standing->has_motion);
  EXPECT_TRUE(walking->has_motion);
  EXPECT_LT(angle_difference_deg(walking->orientation_deg, 270.0f), 1.0f);

  config.join_static_with_moving = true;
  EXPECT_EQ(run().objects.size(), 1u);
}

TEST_F(ReconstructionScene, LabelsCoverEveryObjectPoint) {
  add({{-3.0f, 15.0f}, 90.0f, 4.5f, 1.8f, 1.5f}, 0.0f, -9.0f);
  add({{2.5f, 9.0f}, 90.0f, 4.2f, 1.8f, 1.5f}, 0.0f, 0.0f);
  const auto augmented = augment_points(points, cells, config);
  const ReconstructionResult r = reconstruct(augmented, config);
  ASSERT_EQ(r.objects.size(), 2u);
  ASSERT_EQ(r.point_object.size(), augmented.size());
  ASSERT_EQ(r.cell_object.size(), r.polar_grid.cells.size());
  std::vector<int> per_object(r.objects.size(), 0);
  for (const int o : r.point_object)
    if (o >= 0) ++per_object[static_cast<std::size_t>(o)];
  for (std::size_t o = 0; o < r.objects.size(); ++o) {
    EXPECT_EQ(per_object[o], r.objects[o].point_count);
    EXPECT_GE(r.objects[o].points_in_bounds, r.objects[o].point_count);
  }
  // Every object point lies inside its cuboid's bird's-eye rectangle (with round-off).
  for (std::size_t i = 0; i < augmented.size(); ++i) {
    const int o = r.point_object[i];
    if (o < 0) continue;
    const Cuboid& c = r.objects[static_cast<std::size_t>(o)];
    const float a = c.orientation_deg * test::kPi / 180.0f;
    const Eigen::Vector2f u(std::cos(a), std::sin(a)), w(-u.y(), u.x());
    const Eigen::Vector2f d = Eigen::Vector2f(augmented[i].position.x(), augmented[i].position.z()) - c.centre_xz;
    EXPECT_LE(std::fabs(d.dot(u)), 0.5f * c.length_m + 1e-3f);
    EXPECT_LE(std::fabs(d.dot(w)), 0.5f * c.width_m + 1e-3f);
  }
}

TEST_F(ReconstructionScene, UrbanFrameFindsItsActors) {
  points = test::urban_frame(cells, rng);
  const ReconstructionResult r = run();
  // Ten actors and two building fronts; occlusion may split some of them.
  EXPECT_GE(r.objects.size(), 12u);
  const Cuboid* leader = nearest(r, {0.0f, 16.0f});
  EXPECT_TRUE(leader->has_motion);
  EXPECT_LT(angle_difference_deg(leader->orientation_deg, 90.0f), 2.0f);
  EXPECT_NEAR(leader->speed_mps, 8.0f, 0.3f);
  const Cuboid* crossing = nearest(r, {3.0f, 10.0f});
  EXPECT_TRUE(crossing->has_motion);
  EXPECT_LT(angle_difference_deg(crossing->orientation_deg, 135.0f), 2.0f);
  const Cuboid* incoming = nearest(r, {-2.6f, 20.0f});
  EXPECT_TRUE(incoming->has_motion);
  EXPECT_LT(angle_difference_deg(incoming->orientation_deg, 270.0f), 2.0f);
  const Cuboid* walker_right = nearest(r, {-2.0f, 5.8f});
  const Cuboid* walker_left = nearest(r, {-1.3f, 6.0f});
  ASSERT_NE(walker_right, walker_left);
  EXPECT_LT(angle_difference_deg(walker_right->orientation_deg, 0.0f), 3.0f);
  EXPECT_LT(angle_difference_deg(walker_left->orientation_deg, 180.0f), 3.0f);
  const Cuboid* standing = nearest(r, {4.0f, 8.8f});
  EXPECT_FALSE(standing->has_motion);
  EXPECT_EQ(standing->source, OrientationSource::kGeometry);
}

}  // namespace
}  // namespace pgt::recon
