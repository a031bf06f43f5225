#include "evaluation/pipeline/world_conversion.h"

#include <stdexcept>
#include <string>

namespace pgt::eval {

render::World to_render_world(const sim::RoadGeometry& road, const sim::Scenery& scenery) {
  render::World world;
  world.lanes.reserve(road.lanes.size());
  for (const auto& lane : road.lanes) {
    render::RoadLane l;
    l.centreline = lane.centreline;
    l.width_m = lane.width_m;
    l.is_sidewalk = lane.is_sidewalk;
    world.lanes.push_back(std::move(l));
  }
  world.junctions = road.junctions;
  world.bounds = road.bounds;
  for (const sim::SceneryPolygon& p : scenery.polygons) {
    if (p.key <= 0) throw std::invalid_argument("polygon '" + p.id + "' has key " + std::to_string(p.key) + " (must be > 0)");
    world.solids.push_back({static_cast<std::uint32_t>(p.key), p.outline, p.height_m});
    for (const auto& point : p.outline) world.bounds.extend(point);
  }
  for (const sim::SceneryPole& p : scenery.poles) {
    if (p.key <= 0) throw std::invalid_argument("POI '" + p.id + "' has key " + std::to_string(p.key) + " (must be > 0)");
    render::ActorBox b;
    b.id = static_cast<std::uint32_t>(p.key);
    b.shape = render::ActorShape::kPole;
    b.x = p.position.x();
    b.y = p.position.y();
    b.length_m = b.width_m = 2 * p.radius_m;
    b.height_m = p.height_m;
    world.fixtures.push_back(b);
    world.bounds.extend(p.position);
  }
  return world;
}

std::vector<render::ActorBox> to_render_actors(const std::vector<sim::Actor>& actors) {
  std::vector<render::ActorBox> boxes;
  boxes.reserve(actors.size());
  for (const sim::Actor& a : actors) {
    if (a.key <= 0) throw std::invalid_argument("actor '" + a.id + "' has key " + std::to_string(a.key) + " (must be > 0)");
    render::ActorBox b;
    b.id = static_cast<std::uint32_t>(a.key);
    switch (a.type) {
      case sim::ActorType::kPedestrian: b.shape = render::ActorShape::kPedestrian; break;
      case sim::ActorType::kStaticObstacle:
        b.shape = a.subtype == "box" ? render::ActorShape::kBox : render::ActorShape::kPole;
        break;
      case sim::ActorType::kVehicle:
      case sim::ActorType::kParkedVehicle: b.shape = render::ActorShape::kVehicle; break;
    }
    b.x = a.centre_world.x();
    b.y = a.centre_world.y();
    b.heading_rad = a.heading_world_rad;
    b.length_m = a.length_m;
    b.width_m = a.width_m;
    b.height_m = a.height_m;
    boxes.push_back(b);
  }
  return boxes;
}

render::CameraRig to_camera_rig(const stereo::StereoCamera& camera) {
  render::CameraRig rig;
  rig.width = camera.width;
  rig.height = camera.height;
  rig.focal_px = camera.focal_px;
  rig.baseline_m = camera.baseline_m;
  rig.height_m = camera.height_m;
  rig.pitch_deg = camera.pitch_deg;
  rig.cx = camera.cx.value_or(-1.0);  // the renderer's < 0: the image centre
  rig.cy = camera.cy.value_or(-1.0);
  return rig;
}

render::RigPose to_rig_pose(const sim::Pose2& rig) { return {rig.x, rig.y, rig.heading_rad}; }

}  // namespace pgt::eval
