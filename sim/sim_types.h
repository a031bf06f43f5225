#pragma once
// Plain-data ground truth produced by the SUMO adapter. No libsumo here: every consumer
// (renderer, tracker evaluation, the pgt command) sees only these structs.
//
// Frames (docs/architecture.md, "Frames, units, conventions"): world = SUMO's x east, y north, metres; headings are radians
// counter-clockwise from east. Ego frame: x right, z forward, origin on the road directly
// below the left camera.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace pgt::sim {

enum class ActorType { kVehicle, kPedestrian, kParkedVehicle, kStaticObstacle };

// "vehicle", "pedestrian", "parked_vehicle", "static_obstacle" (the truth.csv spelling).
const char* to_string(ActorType type);

struct Pose2 {
  double x = 0, y = 0;       // m, world
  double heading_rad = 0;    // CCW from east
};

struct Actor {
  std::string id;            // SUMO id, or the scenario's id for static obstacles
  int key = 0;               // stable integer > 0, unique within a run (render id images)
  ActorType type = ActorType::kVehicle;
  std::string subtype;       // static obstacles: pole | sign | box; SUMO actors: their vType id
  Eigen::Vector2d centre_world = Eigen::Vector2d::Zero();    // box centre, m
  double heading_world_rad = 0;                               // forward direction, CCW from east
  Eigen::Vector2d velocity_world = Eigen::Vector2d::Zero();  // ground velocity, m/s
  Eigen::Vector2d centre_ego = Eigen::Vector2d::Zero();      // (x right, z forward), m
  double heading_ego_rad = 0;   // atan2(dir_z, dir_x) of the forward direction in ego axes
  Eigen::Vector2d velocity_ego = Eigen::Vector2d::Zero();    // (vx, vz): ground velocity in ego axes, not relative
  double speed_mps = 0;
  double length_m = 0, width_m = 0, height_m = 0;
};

struct EgoState {
  std::string id;
  Pose2 rig;                 // pose of the ego-frame origin (below the left camera); heading = z axis
  Pose2 front;               // SUMO's reference point: front-bumper centre, same heading
  double speed_mps = 0;      // speed of the ego-frame origin: v_front - yaw_rate * baseline/2
  double yaw_rate_rps = 0;   // positive = CCW (left turn)
  double length_m = 0, width_m = 0, height_m = 0;
};

// What the tracker gets: true rig speed and yaw rate plus seeded Gaussian noise and bias.
struct Odometry {
  double speed_mps = 0;
  double yaw_rate_rps = 0;
};

struct Frame {
  int index = 0;             // 0 = first step with the ego in the simulation
  double time_s = 0;         // SUMO simulation time
  EgoState ego;
  Odometry odometry;
  std::vector<Actor> actors; // everything within the range of interest of the rig, sorted by key
  // Keys of the static scenery (Scenery below) in the id image, ascending: static truth, never an
  // object of its own. Empty when the configuration carries no drawn scenery.
  std::vector<int> scenery_keys;
};

// Static road surface for the renderer, straight from the SUMO net.
struct RoadGeometry {
  struct Lane {
    std::string id;
    std::vector<Eigen::Vector2d> centreline;  // world, m
    double width_m = 0;
    bool is_sidewalk = false;                 // pedestrian-only lane
  };
  std::vector<Lane> lanes;
  std::vector<std::vector<Eigen::Vector2d>> junctions;  // polygons incl. walking areas, world m
  Eigen::AlignedBox2d bounds;                           // of all lanes and junctions
};

// Static scenery from the configuration's additional files (sim/scenery.h, docs/scenery.md):
// polygons that stand up (buildings) and points of interest (poles), world frame. Keys share the
// actors' key space (unique within a run, > 0) and are given at load, before any actor's.
struct SceneryPolygon {
  std::string id;                          // SUMO polygon id
  int key = 0;
  std::string type;                        // SUMO type, e.g. "building.yes"
  std::vector<Eigen::Vector2d> outline;    // world, m: a ring of >= 3 points, not repeating the first
  double height_m = 0;                     // > 0: extruded from the ground to this height
};

struct SceneryPole {
  std::string id;                          // SUMO POI id
  int key = 0;
  std::string type;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // world, m
  double radius_m = 0, height_m = 0;       // > 0
};

struct Scenery {
  std::vector<SceneryPolygon> polygons;    // in SUMO's id order
  std::vector<SceneryPole> poles;
  std::vector<int> keys() const;           // every key, ascending
};

}  // namespace pgt::sim
