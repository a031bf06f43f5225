#pragma once

// Analytic worlds shared by the render tests and benchmarks.

#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "render/stereo_renderer.h"

namespace pgt::render::test {

// One straight driving lane along +x (east) from x = x0 to x = x1, centred on y = 0.
inline World straight_lane(double width_m, double x0 = -10, double x1 = 400) {
  World world;
  RoadLane lane;
  lane.centreline = {Eigen::Vector2d(x0, 0), Eigen::Vector2d(x1, 0)};
  lane.width_m = width_m;
  world.lanes.push_back(lane);
  return world;
}

// A town street: two lanes each way along +x with sidewalks, a crossing street at x = 60
// through a square junction. The ego drives in the first eastbound lane (y = -1.6).
inline World town_street() {
  World world;
  auto lane = [&](double x0, double y0, double x1, double y1, double width, bool sidewalk = false) {
    RoadLane l;
    // Three points, as SUMO shapes have interior vertices (exercises the mitred offsets).
    const Eigen::Vector2d a(x0, y0), b(x1, y1);
    l.centreline = {a, 0.5 * (a + b), b};
    l.width_m = width;
    l.is_sidewalk = sidewalk;
    world.lanes.push_back(l);
  };
  // Eastbound (SUMO lane 0 is rightmost: y = -4.8, lane 1 at -1.6) and westbound lanes,
  // centrelines ordered in their driving direction.
  for (const double y : {-4.8, -1.6}) lane(-20, y, 52, y, 3.2);
  for (const double y : {4.8, 1.6}) lane(52, y, -20, y, 3.2);
  for (const double y : {-4.8, -1.6}) lane(68, y, 220, y, 3.2);
  for (const double y : {4.8, 1.6}) lane(220, y, 68, y, 3.2);
  // Sidewalks 2.5 m wide on both sides.
  lane(-20, -7.65, 52, -7.65, 2.5, true);
  lane(-20, 7.65, 52, 7.65, 2.5, true);
  lane(68, -7.65, 220, -7.65, 2.5, true);
  lane(68, 7.65, 220, 7.65, 2.5, true);
  // Crossing street along y, one lane each way.
  lane(58.4, -80, 58.4, -8, 3.2);
  lane(61.6, -8, 61.6, -80, 3.2);
  lane(58.4, 8, 58.4, 80, 3.2);
  lane(61.6, 80, 61.6, 8, 3.2);
  world.junctions.push_back({Eigen::Vector2d(52, -8), Eigen::Vector2d(68, -8), Eigen::Vector2d(68, 8),
                             Eigen::Vector2d(52, 8)});
  world.bounds = Eigen::AlignedBox2d(Eigen::Vector2d(-20, -80), Eigen::Vector2d(220, 80));
  return world;
}

// Traffic ahead of an ego at (0, -1.6) heading east in town_street().
inline std::vector<ActorBox> town_traffic() {
  std::vector<ActorBox> a;
  auto add = [&](std::uint32_t id, ActorShape shape, double x, double y, double heading, double l, double w,
                 double h) { a.push_back({id, shape, x, y, heading, l, w, h}); };
  add(1, ActorShape::kVehicle, 14, -1.6, 0.0, 4.5, 1.8, 1.5);
  add(2, ActorShape::kVehicle, 28, -4.8, 0.05, 4.2, 1.8, 1.45);
  add(3, ActorShape::kVehicle, 22, 1.6, M_PI, 4.6, 1.85, 1.5);
  add(4, ActorShape::kVehicle, 45, 4.8, M_PI, 5.0, 2.0, 1.9);
  add(5, ActorShape::kVehicle, 60, -20, M_PI / 2, 4.4, 1.8, 1.5);
  add(6, ActorShape::kVehicle, 75, -1.6, 0.0, 4.5, 1.8, 1.5);
  add(7, ActorShape::kVehicle, 90, 1.6, M_PI, 12.0, 2.5, 3.2);
  add(8, ActorShape::kVehicle, 110, -4.8, 0.0, 4.5, 1.8, 1.5);
  add(20, ActorShape::kPedestrian, 18, -7.4, 0.0, 0.3, 0.5, 1.75);
  add(21, ActorShape::kPedestrian, 33, 7.2, M_PI, 0.3, 0.5, 1.7);
  add(22, ActorShape::kPedestrian, 50, -6.5, M_PI / 2, 0.3, 0.5, 1.8);
  add(30, ActorShape::kPole, 25, -8.6, 0.0, 0.2, 0.2, 4.0);
  add(31, ActorShape::kPole, 40, 8.6, 0.0, 0.2, 0.2, 4.0);
  add(40, ActorShape::kBox, 9, -4.4, 0.3, 1.0, 0.8, 0.9);
  return a;
}

}  // namespace pgt::render::test
