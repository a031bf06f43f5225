#pragma once
// What one `pgt run` produces, as plain data: per-frame records, per-object series and the
// flattened metrics. The pipeline fills it; metrics.cpp derives the numbers; report.cpp draws
// and writes it. No library types beyond the standard ones, so every stage can read it.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace pgt::eval {

// One object (SUMO actor or static obstacle) in one frame.
struct ObjectFrame {
  int frame = 0;
  double time_s = 0;
  bool visible = false;            // enough ground-truth cells in the grid (the camera sees it)
  int truth_cells = 0;             // cells the ideal sensor attributes to it
  double truth_speed_mps = 0;      // ground speed
  double truth_orientation_deg = 0;  // atan2(vz, vx) of its velocity in ego axes, [0, 360); heading when static
  double x_m = 0, z_m = 0;         // ego-frame centre
  // From the grid: occupancy-weighted mean velocity of its ground-truth cells.
  std::optional<double> grid_speed_mps, grid_orientation_deg;
  // From the associated cuboid.
  std::optional<double> cuboid_speed_mps;
  std::optional<double> motion_orientation_deg;    // when the cuboid's motion orientation is valid
  std::optional<double> geometry_orientation_deg;  // [0, 180), always when a cuboid is associated
  int cuboid = -1;                 // index into the frame's cuboids (with motion), -1: none
  int cuboid_no_motion = -1;       // the same with motion switched off in labelling
  // From the object layer: the reported track matched to it in this frame (track_matching.h).
  int track_id = -1;               // -1: none
  std::optional<double> track_speed_mps, track_orientation_deg;
  std::optional<double> track_distance_m;  // of the track's centre from the true centre
};

// One reported track (confirmed or coasting) in one frame, for the panels and the run metrics.
struct TrackFrame {
  int id = 0;
  double x_m = 0, z_m = 0, vx_mps = 0, vz_mps = 0;
  double speed_mps = 0, orientation_deg = 0;
  double speed_sigma_mps = 0;      // along its velocity
  double length_m = 0, width_m = 0;  // its extents along the box's first and second axes
  int age = 0, hits = 0;           // frames since its birth; frames it was measured in
  std::vector<std::pair<double, double>> corners_xz;  // its box, counter-clockwise
  std::string truth_id;            // the actor matched to it, empty: none
  bool coasting = false;
  bool moving = false;             // faster than evaluation.dynamic_speed_mps and than 2 sigma of its speed
};

struct ObjectSeries {
  std::string id, type;            // SUMO id; vehicle | pedestrian | parked_vehicle | static_obstacle
  std::vector<ObjectFrame> frames;  // the frames where the actor was in range
};

struct FrameSummary {
  int frame = 0;
  double time_s = 0;
  double ego_speed_mps = 0, ego_yaw_rate_rps = 0;
  std::size_t particles = 0;
  int cuboids = 0;
  std::vector<TrackFrame> tracks;  // the reported tracks
  // Wall time of each stage, ms.
  double sim_ms = 0, render_ms = 0, stereo_ms = 0, measurement_ms = 0, tracking_ms = 0, reconstruction_ms = 0,
         objects_ms = 0, total_ms = 0;
};

struct CheckResult {
  std::string metric;
  std::optional<double> value;   // absent: the metric could not be computed in this run
  std::optional<double> min, max;
  bool pass = false;             // the value is within the bounds
  std::optional<std::string> expect_fail;  // a known failure, with its reason
  // pass | fail | xfail (failed as expected) | xpass (expected to fail, passed: tighten the bound)
  std::string status() const { return pass ? (expect_fail ? "xpass" : "pass") : (expect_fail ? "xfail" : "fail"); }
  bool unexpected_failure() const { return !pass && !expect_fail; }
};

struct RunRecord {
  std::string scenario;
  int frames = 0;
  std::uint64_t seed = 0;
  std::vector<std::pair<std::string, std::string>> settings;  // every parameter with its value
  std::vector<FrameSummary> frame_summaries;
  std::map<std::string, ObjectSeries> objects;               // by SUMO id
  std::map<std::string, double> metrics;                      // flattened metrics.json keys (no checks)
  std::vector<CheckResult> checks;
  std::vector<std::string> warnings;                          // one line each (the ego saw no actor, ...)
};

}  // namespace pgt::eval
