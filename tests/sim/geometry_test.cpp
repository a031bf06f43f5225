#include "sim/geometry.h"

#include <gtest/gtest.h>

#include <cmath>

namespace pgt::sim {
namespace {

TEST(Geometry, SumoAngleToHeading) {
  EXPECT_NEAR(heading_from_sumo_angle(0), M_PI / 2, 1e-12);    // north
  EXPECT_NEAR(heading_from_sumo_angle(90), 0, 1e-12);          // east
  EXPECT_NEAR(heading_from_sumo_angle(180), -M_PI / 2, 1e-12); // south
  EXPECT_NEAR(std::abs(heading_from_sumo_angle(270)), M_PI, 1e-12);
  EXPECT_NEAR(heading_from_sumo_angle(45), M_PI / 4, 1e-12);   // north-east
}

TEST(Geometry, BoxCentreIsHalfALengthBehindTheFront) {
  const Eigen::Vector2d c = box_centre_from_front({10, 5}, M_PI / 2, 4.0);  // heading north
  EXPECT_NEAR(c.x(), 10, 1e-12);
  EXPECT_NEAR(c.y(), 3, 1e-12);
}

TEST(Geometry, RigOriginIsHalfABaselineLeftOfTheFront) {
  const Pose2 rig = rig_pose_from_front({0, 0, 0}, 0.3);  // heading east: left is north
  EXPECT_NEAR(rig.x, 0, 1e-12);
  EXPECT_NEAR(rig.y, 0.15, 1e-12);
  EXPECT_NEAR(rig.heading_rad, 0, 1e-12);
  // A left turn slows the left point.
  EXPECT_NEAR(offset_point_speed(10, 0.5, 0.15), 10 - 0.075, 1e-12);
}

TEST(Geometry, EgoTransformAxes) {
  const EgoTransform t({1, 2, M_PI / 2});  // at (1, 2) facing north: right is east
  const Eigen::Vector2d p = t.point_to_ego({4, 12});
  EXPECT_NEAR(p.x(), 3, 1e-12);   // 3 m to the right
  EXPECT_NEAR(p.y(), 10, 1e-12);  // 10 m ahead
  // Moving north-west in the world = left and away = 135 deg in the ego frame.
  EXPECT_NEAR(t.heading_to_ego(3 * M_PI / 4) * 180 / M_PI, 135, 1e-9);
  const Eigen::Vector2d v = t.vector_to_ego({0, -2});  // southwards: approaching
  EXPECT_NEAR(v.x(), 0, 1e-12);
  EXPECT_NEAR(v.y(), -2, 1e-12);
}

std::vector<Eigen::Vector2d> arc(double radius, int vertices_per_degree, double from_deg, double to_deg) {
  std::vector<Eigen::Vector2d> shape;
  const int n = static_cast<int>((to_deg - from_deg) * vertices_per_degree);
  for (int i = 0; i <= n; ++i) {
    const double a = (from_deg + (to_deg - from_deg) * i / n) * M_PI / 180;
    shape.emplace_back(radius * std::cos(a), radius * std::sin(a));
  }
  return shape;
}

TEST(Geometry, PathCurvatureOnAnArcIsOneOverRadius) {
  const double radius = 30;
  const auto ccw = arc(radius, 1, -90, 180);
  // A point on a chord between vertices, not a vertex: the fit must not care.
  const double a = 10.5 * M_PI / 180;
  const Eigen::Vector2d chord_point = 0.5 * (ccw[100] + ccw[101]);
  const auto g = path_geometry_at(ccw, chord_point);
  ASSERT_TRUE(g.has_value());
  EXPECT_NEAR(g->curvature_per_m, 1 / radius, 1e-3 / radius);
  EXPECT_NEAR(g->heading_rad, a + M_PI / 2, 1e-4);  // tangent of CCW motion at angle 10.5 deg

  // The same circle driven clockwise turns right: negative curvature.
  std::vector<Eigen::Vector2d> cw(ccw.rbegin(), ccw.rend());
  const auto r = path_geometry_at(cw, chord_point);
  ASSERT_TRUE(r.has_value());
  EXPECT_NEAR(r->curvature_per_m, -1 / radius, 1e-3 / radius);
  EXPECT_NEAR(std::remainder(r->heading_rad - (a - M_PI / 2), 2 * M_PI), 0, 1e-4);
}

TEST(Geometry, PathCurvatureOnAStraightIsZero) {
  const std::vector<Eigen::Vector2d> line = {{0, 0}, {10, 10}, {20, 20}, {30, 30}};
  const auto g = path_geometry_at(line, {12, 12.0});
  ASSERT_TRUE(g.has_value());
  EXPECT_EQ(g->curvature_per_m, 0);
  EXPECT_NEAR(g->heading_rad, M_PI / 4, 1e-12);
  EXPECT_FALSE(path_geometry_at({{1, 1}}, {0, 0}).has_value());
}

}  // namespace
}  // namespace pgt::sim
