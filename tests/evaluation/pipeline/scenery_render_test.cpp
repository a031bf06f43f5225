// SUMO scenery through the conversion into the renderer (tests/data/scenery): the building's west
// wall, fronto-parallel to the ego heading east, shows the polygon's key over the pixels it
// projects to, at the closed-form depth (wall x - camera x); the POI's pole shows its key; a truck
// vType renders taller and wider than a car at the same distance.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "evaluation/pipeline/world_conversion.h"
#include "render/stereo_renderer.h"
#include "sim/simulation.h"

namespace pgt::eval {
namespace {
namespace fs = std::filesystem;

const fs::path kSceneryConfig = fs::path(PGT_BINARY_DIR) / "test_data" / "scenery" / "scenery.sumocfg";

struct Scene {
  sim::Frame frame;
  sim::Scenery scenery;
  render::CameraRig rig;
  render::StereoFrame images;
};

const Scene& scene() {
  static const Scene s = [] {
    Scene out;
    sim::SimulationConfig config;
    config.sumocfg = kSceneryConfig;
    config.ego_id = "ego";
    sim::Simulation simulation(config);
    out.frame = simulation.next();
    out.scenery = simulation.scenery();
    render::StereoRenderer renderer(out.rig, to_render_world(simulation.road(), out.scenery));
    out.images = renderer.render(to_rig_pose(out.frame.ego.rig), to_render_actors(out.frame.actors));
    return out;
  }();
  return s;
}

int key_of(const std::string& id) {
  for (const auto& p : scene().scenery.polygons)
    if (p.id == id) return p.key;
  for (const auto& p : scene().scenery.poles)
    if (p.id == id) return p.key;
  for (const auto& a : scene().frame.actors)
    if (a.id == id) return a.key;
  ADD_FAILURE() << "no " << id;
  return -1;
}

// Pixel bounds of an id in the left image.
struct Extent {
  int u0 = 1 << 30, u1 = -1, v0 = 1 << 30, v1 = -1;
  long pixels = 0;
};
Extent extent_of(int key) {
  const auto& im = scene().images;
  Extent e;
  for (int v = 0; v < im.height; ++v)
    for (int u = 0; u < im.width; ++u)
      if (static_cast<int>(im.ids[static_cast<std::size_t>(v * im.width + u)]) == key) {
        e.u0 = std::min(e.u0, u), e.u1 = std::max(e.u1, u);
        e.v0 = std::min(e.v0, v), e.v1 = std::max(e.v1, v);
        ++e.pixels;
      }
  return e;
}

TEST(SceneryRender, TheBuildingsWallHoldsItsIdAtTheClosedFormDepth) {
  const Scene& s = scene();
  const sim::Pose2& rig = s.frame.ego.rig;
  ASSERT_EQ(rig.heading_rad, 0.0);  // a straight lane along +x: camera x = -world y, depth = world x
  // The west wall x = 60, y -20..-8, z from the ground to 12 m; the camera 1.3 m up at the rig.
  const double depth = 60.0 - rig.x;
  const double f = s.rig.focal_px, cu = s.rig.principal_u(), cv = s.rig.principal_v();
  const double u_left = cu + f * (rig.y - (-8.0)) / depth, u_right = cu + f * (rig.y - (-20.0)) / depth;
  const double v_top = cv + f * (s.rig.height_m - 12.0) / depth, v_bottom = cv + f * s.rig.height_m / depth;
  const int house = key_of("house");
  int checked = 0;
  // Pixel centres at least one pixel inside the projected wall.
  for (int v = static_cast<int>(std::ceil(v_top + 1)); v <= static_cast<int>(std::floor(v_bottom - 1)); ++v)
    for (int u = static_cast<int>(std::ceil(u_left + 1)); u <= static_cast<int>(std::floor(u_right - 1)); ++u) {
      const auto i = static_cast<std::size_t>(v * s.images.width + u);
      ASSERT_EQ(static_cast<int>(s.images.ids[i]), house) << "u " << u << " v " << v;
      ASSERT_NEAR(s.images.depth[i], depth, 1e-4 * depth) << "u " << u << " v " << v;
      ++checked;
    }
  EXPECT_GT(checked, 10000);  // ~128 x 128 px of wall
  // Just beyond the wall's right (south) edge the house ends; to its left the north face (y = -8,
  // x 60..72, seen obliquely since the camera is north of it) reaches its far corner's column.
  const int v_mid = static_cast<int>(0.5 * (v_top + v_bottom));
  const int u_out = static_cast<int>(std::ceil(u_right + 1));
  EXPECT_NE(static_cast<int>(s.images.ids[static_cast<std::size_t>(v_mid * s.images.width + u_out)]), house);
  const double u_far_corner = cu + f * (rig.y - (-8.0)) / (72.0 - rig.x);
  // Pixel-centre coordinates (render/stereo_renderer.h): column i is covered when u = i lies inside.
  const Extent e = extent_of(house);
  EXPECT_EQ(e.u0, static_cast<int>(std::ceil(u_far_corner)));
  EXPECT_EQ(e.u1, static_cast<int>(std::floor(u_right)));
  EXPECT_GE(e.v0, static_cast<int>(std::floor(v_top)));
  EXPECT_LE(e.v0, static_cast<int>(std::ceil(v_top)));
}

TEST(SceneryRender, ThePoiIsAPoleWithItsId) {
  const Scene& s = scene();
  const sim::Pose2& rig = s.frame.ego.rig;
  const int lamp = key_of("lamp");
  // The pole at (45, 6), 4 m tall, radius 0.15 m: its centre column at its distance.
  const double z = 45.0 - rig.x;
  const int u = static_cast<int>(std::lround(s.rig.principal_u() + s.rig.focal_px * (rig.y - 6.0) / z));
  const int v = static_cast<int>(std::lround(s.rig.principal_v() + s.rig.focal_px * (s.rig.height_m - 2.0) / z));
  const auto i = static_cast<std::size_t>(v * s.images.width + u);
  EXPECT_EQ(static_cast<int>(s.images.ids[i]), lamp);
  EXPECT_GT(s.images.depth[i], z - 0.15 - 1e-3);
  EXPECT_LT(s.images.depth[i], z);
  // Its top is at 4 m: a pixel column ~3.1 px wide, from v(4 m) to the ground.
  const Extent e = extent_of(lamp);
  EXPECT_NEAR(e.v0, s.rig.principal_v() + s.rig.focal_px * (s.rig.height_m - 4.0) / z, 1.5);
  EXPECT_LE(e.u1 - e.u0 + 1, 5);
}

TEST(SceneryRender, ATruckRendersLargerThanACar) {
  const Extent car = extent_of(key_of("car")), truck = extent_of(key_of("truck"));
  ASSERT_GT(car.pixels, 0);
  ASSERT_GT(truck.pixels, 0);
  // Both rear faces are near the same distance (front bumpers at x = 35 m): the truck is 3.6 m
  // tall and 2.5 m wide, the car 1.5 m and 1.8 m.
  EXPECT_GT(truck.v1 - truck.v0, 2 * (car.v1 - car.v0));
  EXPECT_GT(truck.u1 - truck.u0, car.u1 - car.u0);
  EXPECT_GT(truck.pixels, 2 * car.pixels);
}

// Without scenery the conversion gives the same world as before it knew of scenery.
TEST(SceneryRender, NoSceneryNoSolidsAndTheSameBounds) {
  sim::RoadGeometry road;
  road.lanes.push_back({"l", {Eigen::Vector2d(0, 0), Eigen::Vector2d(10, 0)}, 3.2, false});
  road.bounds.extend(Eigen::Vector2d(0, 0)).extend(Eigen::Vector2d(10, 0));
  const render::World w = to_render_world(road);
  EXPECT_TRUE(w.solids.empty());
  EXPECT_TRUE(w.fixtures.empty());
  EXPECT_EQ(w.bounds.min(), road.bounds.min());
  EXPECT_EQ(w.bounds.max(), road.bounds.max());
  const render::World with = to_render_world(road, scene().scenery);
  EXPECT_EQ(with.solids.size(), 3u);
  EXPECT_EQ(with.fixtures.size(), 1u);
  EXPECT_EQ(with.bounds.min(), Eigen::Vector2d(-60, -30));  // the shed and tower behind the ego
}

}  // namespace
}  // namespace pgt::eval
