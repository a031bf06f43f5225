#pragma once
// The simulation's plain data (sim/sim_types.h) and the scenario's camera as the renderer
// takes them (render/stereo_renderer.h). Shared by `pgt render` and the pipeline.
#include <vector>

#include "evaluation/scenario/scenario.h"
#include "render/stereo_renderer.h"
#include "sim/sim_types.h"

namespace pgt::eval {

// Lanes (sidewalks kept as such), junction polygons and the net's bounds; with scenery, its
// polygons as solids and its POIs as pole fixtures (id = key), and the bounds grown to hold them
// (the ground reaches under every building).
render::World to_render_world(const sim::RoadGeometry& road, const sim::Scenery& scenery = {});

// One box per actor, id = actor key: pedestrians kPedestrian; static obstacles kPole for
// poles and signs (a sign is drawn as its post), kBox for boxes; vehicles and parked vehicles
// kVehicle. Throws std::invalid_argument for an actor key <= 0 (the id image reserves 0).
std::vector<render::ActorBox> to_render_actors(const std::vector<sim::Actor>& actors);

// The renderer's rig for the scenario's camera (principal point unset: image centre).
render::CameraRig to_camera_rig(const stereo::StereoCamera& camera);

// The renderer's pose of the ego-frame origin (the road below the left camera).
render::RigPose to_rig_pose(const sim::Pose2& rig);

}  // namespace pgt::eval
