#pragma once

// Renders what a rectified stereo pair on the ego sees, plus the exact truth behind every
// left pixel (linear depth and actor id). No GL headers here: see gl_context.h.
//
// Frames and conventions
// - World: x east, y north, z up (metres); headings in radians counter-clockwise from east.
// - Ego frame (the tracker's): x right, z forward, origin on the road below the LEFT camera.
//   RigPose places that origin in the world and gives the heading of its forward axis.
// - Left camera centre: origin + height_m up. Right camera: baseline_m further along the
//   ego's x (right) axis. Both optical axes are parallel; pitch_deg > 0 tilts them down.
//   Two faults break that ideal (both zero by default): CameraRig::right_rotation turns the right
//   camera about its own centre (a rectification error), RigPose::pitch_deg adds the vehicle
//   body's pitch to both cameras (about their centres) in one frame.
// - Pixel-centre coordinates: pixel (column i, row j) has its centre at (u, v) = (i, j),
//   so the image spans u in [-0.5, width - 0.5]. A camera-frame point (X right, Y down,
//   Z along the optical axis) projects to u = cx + focal_px X / Z, v = cy + focal_px Y / Z.
//   The default principal point is the image centre, cx = (width - 1) / 2, cy = (height - 1) / 2.
// - Depth is Z along the left optical axis, so SGBM disparity = baseline_m focal_px / depth.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "params/parameter_error.h"
#include "render/gl_context.h"
#include "render/render_error.h"

namespace pgt::render {

// A small rotation of the right camera about its centre, in its own axes (x right, y down, z
// optical axis), applied as yaw, then pitch, then roll; degrees. Its image effect (closed forms,
// tested in tests/render/sensor_faults_test.cpp), f the focal length, (x, y) = (u - cx, v - cy):
// - pitch_deg > 0 tilts the right camera down about its x axis: every point's right-image row
//   moves to y_R = f tan(atan(y_L / f) - pitch), about -f tan(pitch) near the centre: a vertical
//   disparity the same at every column.
// - yaw_deg > 0 turns it right about its y axis: x_R = f tan(atan(x / f) - yaw) for a point at
//   x (nominal right-image column); near the centre disparities grow by f tan(yaw) (things seem
//   nearer).
// - roll_deg > 0 turns its x axis toward its y axis about the optical axis: the image turns by
//   -roll, a horizontal line gets slope dv/du = -tan(roll), and the vertical disparity at column
//   x is about -x sin(roll).
struct RightCameraRotation {
  double pitch_deg = 0;
  double yaw_deg = 0;
  double roll_deg = 0;
  bool any() const { return pitch_deg != 0 || yaw_deg != 0 || roll_deg != 0; }
};

struct CameraRig {
  int width = 640;          // pixels
  int height = 480;         // pixels
  double focal_px = 600;    // focal length, pixels (same for both axes and both eyes)
  double baseline_m = 0.30; // left-to-right camera distance, metres
  double height_m = 1.3;    // left camera centre above the road, metres
  double pitch_deg = 0.0;   // > 0 tilts both optical axes down toward the road, degrees
  double cx = -1;           // principal point, pixel-centre coordinates; < 0: (width - 1) / 2
  double cy = -1;           // < 0: (height - 1) / 2
  double far_m = 200;       // depth beyond which nothing is drawn (reads as sky), metres
  double near_m = 0.05;     // depth below which geometry is clipped, metres
  RightCameraRotation right_rotation;  // rectification error of the right camera (none by default)

  double principal_u() const { return cx >= 0 ? cx : 0.5 * (width - 1); }
  double principal_v() const { return cy >= 0 ? cy : 0.5 * (height - 1); }
};

// The first field out of its range, keyed "CameraRig.<field>"; nullopt when usable. The
// renderer's constructors throw std::invalid_argument with its text.
std::optional<params::ParameterError> validate(const CameraRig& rig);

struct RigPose {
  double x = 0;            // world position of the ego origin (road below the left camera), m
  double y = 0;
  double heading_rad = 0;  // forward axis, CCW from east
  double pitch_deg = 0;    // the body's pitch this frame, added to CameraRig::pitch_deg (> 0 nose down)
};

enum class ActorShape { kVehicle, kPedestrian, kPole, kBox };

// An actor's oriented bounding box standing on the road (z = 0). The rendered shape fits
// inside the box: vehicles get wheels, body and cabin; pedestrians legs, torso and head;
// poles an octagonal prism; boxes the box itself.
struct ActorBox {
  std::uint32_t id = 0;     // > 0, written into the id image
  ActorShape shape = ActorShape::kBox;
  double x = 0, y = 0;      // world position of the box centre (on the ground), m
  double heading_rad = 0;   // direction of the length axis, CCW from east
  double length_m = 1, width_m = 1, height_m = 1;
};

struct RoadLane {
  std::vector<Eigen::Vector2d> centreline;  // world x/y, metres (SUMO lane shape)
  double width_m = 3.2;
  bool is_sidewalk = false;  // drawn raised (kerb) with its own texture, no markings
};

// Static scenery standing on the ground (a building): the outline extruded from the ground to
// height_m, walls and a flat roof, each face with its own texture, id in the id image.
struct ScenerySolid {
  std::uint32_t id = 0;                      // > 0
  std::vector<Eigen::Vector2d> outline;      // world x/y, metres: a simple ring, either orientation
  double height_m = 0;                       // > 0
};

struct World {
  std::vector<RoadLane> lanes;
  std::vector<std::vector<Eigen::Vector2d>> junctions;  // polygons (SUMO junction shapes)
  // Static scenery, built into the static vertex buffer once (not per frame): solids, and
  // fixed actor shapes such as poles (ids > 0, written into the id image like actors').
  std::vector<ScenerySolid> solids;
  std::vector<ActorBox> fixtures;
  // Ground is drawn over these bounds grown by ground_margin_m. When empty, the bounding
  // box of all lane and junction points is used; with no road at all there is no ground.
  Eigen::AlignedBox2d bounds;
  double ground_margin_m = 100;
};

struct StereoFrame {
  int width = 0, height = 0;
  std::vector<std::uint8_t> left, right;  // grey, row-major, top row first (OpenCV order)
  std::vector<float> depth;               // left camera Z, metres; +inf where sky
  std::vector<std::uint32_t> ids;         // left camera actor id; 0 = road, ground, sky
  // The pose's body pitch the images were rendered with (RigPose::pitch_deg), degrees: the
  // depth image is Z along the left optical axis pitched by rig.pitch_deg + body_pitch_deg.
  double body_pitch_deg = 0;
};

// Owns one GL context and the static road geometry; renders one frame per call.
// Not thread-safe; use a renderer from one thread at a time. Output is deterministic:
// the same rig, world, pose and actors give identical bytes.
class StereoRenderer {
 public:
  // Throws std::invalid_argument for an invalid rig, RenderError when no GL context can be
  // made or the GL setup fails.
  StereoRenderer(const CameraRig& rig, const World& world);
  // Same, on a given context (tests, or another platform's context).
  StereoRenderer(const CameraRig& rig, const World& world, std::unique_ptr<GlContext> context);
  ~StereoRenderer();
  StereoRenderer(StereoRenderer&&) noexcept;
  StereoRenderer& operator=(StereoRenderer&&) noexcept;
  StereoRenderer(const StereoRenderer&) = delete;
  StereoRenderer& operator=(const StereoRenderer&) = delete;

  // Throws std::invalid_argument for an actor with id 0, RenderError on a GL failure.
  StereoFrame render(const RigPose& pose, const std::vector<ActorBox>& actors);
  // Same, reusing `frame`'s buffers (no per-frame allocation of the ~3 MB of images: fresh
  // pages cost page faults that are a large share of a 640x480 frame). On an exception the
  // frame's contents are unspecified.
  void render_into(const RigPose& pose, const std::vector<ActorBox>& actors, StereoFrame& frame);

  const CameraRig& rig() const;
  // The context's one-line description, e.g. "OSMesa, OpenGL 4.5 core (llvmpipe ...)".
  std::string context_description() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pgt::render
