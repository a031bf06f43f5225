#include "render/scene_mesh.h"

#include <gtest/gtest.h>

#include <cmath>

namespace pgt::render::mesh {
namespace {

double triangle_area(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  const Eigen::Vector2d u = b - a, v = c - a;
  return 0.5 * (u.x() * v.y() - u.y() * v.x());
}

TEST(TriangulatePolygon, NonConvexPolygonIsCoveredExactlyInEitherOrientation) {
  // An L-shaped junction outline, area 3 * 1 + 1 * 2 = 5 m^2, with a closing duplicate point.
  Polyline l_shape = {{0, 0}, {3, 0}, {3, 1}, {1, 1}, {1, 3}, {0, 3}, {0, 0}};
  for (int pass = 0; pass < 2; ++pass) {
    const auto tris = triangulate_polygon(l_shape);
    ASSERT_EQ(tris.size(), 4u);
    double area = 0;
    for (const auto& t : tris) {
      const double a = triangle_area(l_shape[t[0]], l_shape[t[1]], l_shape[t[2]]);
      EXPECT_GT(a, 0) << "every triangle counter-clockwise";
      area += a;
    }
    EXPECT_NEAR(area, 5.0, 1e-12);
    std::reverse(l_shape.begin(), l_shape.end());
  }
}

TEST(OffsetPolyline, RightAngleCornerIsMitred) {
  const Polyline line = {{0, 0}, {10, 0}, {10, 10}};
  const Polyline left = offset_polyline(line, 1.0);
  ASSERT_EQ(left.size(), 3u);
  EXPECT_TRUE(left[0].isApprox(Eigen::Vector2d(0, 1)));
  EXPECT_TRUE(left[1].isApprox(Eigen::Vector2d(9, 1)));  // inner corner of a left turn
  EXPECT_TRUE(left[2].isApprox(Eigen::Vector2d(9, 10)));
  const Polyline right = offset_polyline(line, -1.0);
  EXPECT_TRUE(right[1].isApprox(Eigen::Vector2d(11, -1)));
}

// Markings of two adjacent lanes 90 m long: solid edge lines on the outer edges (0.15 m wide),
// one dashed separator between them (0.12 m wide, 3 m of every 9 m), drawn once.
TEST(BuildStaticScene, SolidEdgesDashedSeparatorsAndSolidCentreLines) {
  World world;
  for (const double y : {-1.6, 1.6}) {
    RoadLane lane;
    lane.centreline = {Eigen::Vector2d(0, y), Eigen::Vector2d(90, y)};
    lane.width_m = 3.2;
    world.lanes.push_back(lane);
  }
  const std::vector<Vertex> scene = build_static_scene(world, Eigen::Vector2d::Zero());
  double outer_area = 0, separator_area = 0;
  for (std::size_t i = 0; i + 2 < scene.size(); i += 3) {
    if (std::abs(scene[i].position[2] - kMarkingZ) > 1e-6) continue;
    Eigen::Vector2d p[3];
    for (int k = 0; k < 3; ++k) p[k] = Eigen::Vector2d(scene[i + k].position[0], scene[i + k].position[1]);
    const double area = std::abs(triangle_area(p[0], p[1], p[2]));
    const double y = (p[0].y() + p[1].y() + p[2].y()) / 3;
    (std::abs(y) < 0.5 ? separator_area : outer_area) += area;
  }
  EXPECT_NEAR(outer_area, 2 * 90 * kEdgeLineWidth, 1e-3);
  EXPECT_NEAR(separator_area, 10 * kDashLength * kSeparatorWidth, 1e-3);

  // The same two lanes in opposite directions: the shared edge is a solid centre line, drawn
  // by both lanes (coincident), and there are no dashes.
  std::reverse(world.lanes[1].centreline.begin(), world.lanes[1].centreline.end());
  double centre_area = 0;
  const std::vector<Vertex> opposing = build_static_scene(world, Eigen::Vector2d::Zero());
  for (std::size_t i = 0; i + 2 < opposing.size(); i += 3) {
    if (std::abs(opposing[i].position[2] - kMarkingZ) > 1e-6) continue;
    Eigen::Vector2d p[3];
    for (int k = 0; k < 3; ++k) p[k] = Eigen::Vector2d(opposing[i + k].position[0], opposing[i + k].position[1]);
    if (std::abs((p[0].y() + p[1].y() + p[2].y()) / 3) < 0.5) centre_area += std::abs(triangle_area(p[0], p[1], p[2]));
  }
  EXPECT_NEAR(centre_area, 2 * 90 * kEdgeLineWidth, 1e-3);
}

TEST(AppendActor, EveryShapeFitsItsBoxAndCarriesItsId) {
  for (const ActorShape shape :
       {ActorShape::kVehicle, ActorShape::kPedestrian, ActorShape::kPole, ActorShape::kBox}) {
    const ActorBox actor{7, shape, 5.0, -2.0, 0.6, 4.4, 1.8, 1.5};
    std::vector<Vertex> out;
    append_actor(out, actor, Eigen::Vector2d(1.0, 1.0));
    ASSERT_FALSE(out.empty());
    const Eigen::Vector2d forward(std::cos(0.6), std::sin(0.6)), left(-std::sin(0.6), std::cos(0.6));
    for (const Vertex& v : out) {
      const Eigen::Vector2d d = Eigen::Vector2d(v.position[0] + 1.0, v.position[1] + 1.0) - Eigen::Vector2d(5, -2);
      EXPECT_LE(std::abs(d.dot(forward)), 0.5 * 4.4 + 1e-5);
      EXPECT_LE(std::abs(d.dot(left)), 0.5 * 1.8 + 1e-5);
      EXPECT_GE(v.position[2], -1e-6f);
      EXPECT_LE(v.position[2], 1.5f + 1e-5f);
      EXPECT_EQ(v.id, 7u);
    }
  }
  std::vector<Vertex> out;
  EXPECT_THROW(append_actor(out, ActorBox{}, Eigen::Vector2d::Zero()), std::invalid_argument);
}

TEST(Hash32, DifferentInputsGiveDifferentSeeds) {
  EXPECT_EQ(hash32(1, 2), hash32(1, 2));
  EXPECT_NE(hash32(1, 2), hash32(2, 1));
  EXPECT_NE(hash32(1, 0), hash32(1, 1));
}

}  // namespace
}  // namespace pgt::render::mesh
