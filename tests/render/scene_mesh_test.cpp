#include "render/scene_mesh.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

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

// Found by fuzz_scene_mesh: a lane 1e300 m long dashed its markings every 9 m, forever. A network
// beyond kMaxSceneExtentM, or with a point that is not finite, is refused at once instead.
TEST(BuildStaticScene, RefusesNetworksItCannotDraw) {
  auto world_with = [](Eigen::Vector2d far_point, double width = 3.2) {
    World w;
    w.lanes.push_back({{{0, 0}, far_point}, width, false});
    w.lanes.push_back({{{0, 3.2}, far_point + Eigen::Vector2d(0, 3.2)}, width, false});  // a neighbour: dashed separator
    return w;
  };
  EXPECT_NO_THROW(build_static_scene(world_with({2000, 0}), {0, 0}));
  EXPECT_THROW(build_static_scene(world_with({1e300, 0}), {0, 0}), std::invalid_argument);
  EXPECT_THROW(build_static_scene(world_with({2.0 * kMaxSceneExtentM, 0}), {0, 0}), std::invalid_argument);
  EXPECT_THROW(build_static_scene(world_with({std::nan(""), 0}), {0, 0}), std::invalid_argument);
  EXPECT_THROW(build_static_scene(world_with({100, 0}, INFINITY), {0, 0}), std::invalid_argument);
  World junction;
  junction.junctions.push_back({{0, 0}, {10, 0}, {INFINITY, 10}});
  EXPECT_THROW(build_static_scene(junction, {0, 0}), std::invalid_argument);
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


// An L-shaped building (area 5 m^2, perimeter 12 m) 6 m tall: one wall per edge (6 x 2 triangles)
// from the ground to 6 m, a roof of 4 triangles covering the outline exactly, all with its id;
// wall normals (by their shading) point outward whatever the outline's orientation.
TEST(AppendSolid, WallsAndRoofOfAnExtrudedOutline) {
  Polyline l_shape = {{10, 0}, {13, 0}, {13, 1}, {11, 1}, {11, 3}, {10, 3}};
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<Vertex> out;
    append_solid(out, {42, l_shape, 6.0}, Eigen::Vector2d(10, 0));
    ASSERT_EQ(out.size(), 3u * (6 * 2 + 4));
    double wall_area = 0, roof_area = 0;
    for (std::size_t i = 0; i < out.size(); i += 3) {
      EXPECT_EQ(out[i].id, 42u);
      bool roof = true;
      for (int k = 0; k < 3; ++k) {
        roof = roof && std::abs(out[i + k].position[2] - 6.0f) < 1e-6f;
        EXPECT_GE(out[i + k].position[0], -1e-6f);  // scene coordinates: origin (10, 0) subtracted
        EXPECT_LE(out[i + k].position[0], 3.0f + 1e-6f);
      }
      Eigen::Vector3d p[3];
      for (int k = 0; k < 3; ++k) p[k] = Eigen::Vector3d(out[i + k].position[0], out[i + k].position[1], out[i + k].position[2]);
      const double area = 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).norm();
      (roof ? roof_area : wall_area) += area;
    }
    EXPECT_NEAR(roof_area, 5.0, 1e-5);
    EXPECT_NEAR(wall_area, 12.0 * (6.0 - kGroundZ), 1e-4);
    // The east wall (x = 13 -> scene 3, facing +x) is lit as a face toward the sun's +x side; the
    // west wall (x = 10, facing -x) darker: the same for both orientations of the outline.
    float east = -1, west = -1;
    for (std::size_t i = 0; i < out.size(); i += 3) {
      const bool vertical = std::abs(out[i].position[2] - out[i + 2].position[2]) > 1 ||
                            std::abs(out[i].position[2] - out[i + 1].position[2]) > 1;
      if (!vertical) continue;
      if (std::abs(out[i].position[0] - 3.0f) < 1e-6f && std::abs(out[i + 1].position[0] - 3.0f) < 1e-6f) east = out[i].albedo;
      if (std::abs(out[i].position[0]) < 1e-6f && std::abs(out[i + 1].position[0]) < 1e-6f) west = out[i].albedo;
    }
    EXPECT_GT(east, west);
    std::reverse(l_shape.begin(), l_shape.end());
  }
}

TEST(AppendSolid, RejectsIdZeroAndBadHeightsAndSkipsDegenerateOutlines) {
  std::vector<Vertex> out;
  const Polyline square = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  EXPECT_THROW(append_solid(out, {0, square, 5.0}, Eigen::Vector2d::Zero()), std::invalid_argument);
  EXPECT_THROW(append_solid(out, {1, square, 0.0}, Eigen::Vector2d::Zero()), std::invalid_argument);
  append_solid(out, {1, {{0, 0}, {1, 0}, {0, 0}}, 5.0}, Eigen::Vector2d::Zero());
  append_solid(out, {1, {{0, 0}, {1, 0}, {2, 0}}, 5.0}, Eigen::Vector2d::Zero());  // no area
  EXPECT_TRUE(out.empty());
}

// Scenery goes first in the static buffer; a world without scenery builds the very same vertices.
TEST(BuildStaticScene, SceneryComesFirstAndNoSceneryChangesNothing) {
  World world;
  RoadLane lane;
  lane.centreline = {Eigen::Vector2d(0, 0), Eigen::Vector2d(50, 0)};
  world.lanes.push_back(lane);
  const std::vector<Vertex> plain = build_static_scene(world, Eigen::Vector2d(25, 0));
  World with = world;
  with.solids.push_back({7, {{10, 5}, {20, 5}, {20, 15}, {10, 15}}, 8.0});
  ActorBox pole;
  pole.id = 8;
  pole.shape = ActorShape::kPole;
  pole.x = 30;
  pole.y = -5;
  pole.length_m = pole.width_m = 0.3;
  pole.height_m = 3;
  with.fixtures.push_back(pole);
  const std::vector<Vertex> scene = build_static_scene(with, Eigen::Vector2d(25, 0));
  const std::size_t solid = 3 * (4 * 2 + 2), prism = 8 * 6 + 8 * 3;
  ASSERT_EQ(scene.size(), plain.size() + solid + prism);
  for (std::size_t i = 0; i < solid; ++i) EXPECT_EQ(scene[i].id, 7u);
  for (std::size_t i = solid; i < solid + prism; ++i) EXPECT_EQ(scene[i].id, 8u);
  EXPECT_EQ(std::memcmp(scene.data() + solid + prism, plain.data(), plain.size() * sizeof(Vertex)), 0);
}

}  // namespace
}  // namespace pgt::render::mesh
