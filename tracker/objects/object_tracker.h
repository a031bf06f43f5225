#pragma once
// The object layer (beyond the paper; docs/tracks.md): one Kalman track per obstacle, above the
// particle grid. Each frame: predict every track and carry it into the new ego frame (the exact
// rigid motion the grid uses), merge the fragments of one object inside a confirmed track's box,
// associate tracks with measurements globally (Mahalanobis-gated Hungarian), update each matched
// track with the ends of the object that are seen (box_fit.h: an end is the centre plus or minus
// half the extent, and the extents are in the state, so a view that grows as the object comes into
// sight moves the extent, not the track), then confirm, coast and delete tracks, merge two tracks
// of one vehicle, and start tracks.
//
// Eigen only; plain data in (bird's-eye clusters, odometry), plain data out (tracks).
#include <array>
#include <vector>

#include <Eigen/Core>

#include "tracker/grid/ego_motion.h"
#include "tracker/grid/velocity_hint.h"
#include "tracker/objects/box_fit.h"
#include "tracker/objects/object_config.h"

namespace pgt::objects {

enum class TrackStatus { kTentative, kConfirmed, kCoasting };
const char* to_string(TrackStatus status);  // "tentative" | "confirmed" | "coasting"

// One motion hypothesis of a track (the interacting multiple model's; a single one for cv and ca):
// its state and covariance as Track's, its process noise and its probability.
struct MotionHypothesis {
  Eigen::VectorXd state;
  Eigen::MatrixXd covariance;
  double noise = 0;        // white acceleration (cv) or jerk (ca) density
  double probability = 1;
  // In a constant-acceleration state: this hypothesis moves at constant velocity, its acceleration
  // held at 0 (imm_cv_ca's first model).
  bool zero_acceleration = false;
};

struct Track {
  int id = 0;  // unique within a run, from 1
  TrackStatus status = TrackStatus::kTentative;
  // Ego frame of the current frame: (px, pz) the box centre, (vx, vz) its ground velocity in ego
  // axes, (ax, az) with the constant-acceleration model, then the extents along the two box axes:
  // the probability-weighted combination of the hypotheses.
  Eigen::VectorXd state;
  Eigen::MatrixXd covariance;
  std::vector<MotionHypothesis> hypotheses;
  // The hypotheses are a new track's velocity modes (objects.birth_modes): one motion model, no
  // switching between them, merged after confirm_window frames.
  bool birth_modes = false;
  double axis_angle_rad = 0;         // the box's first axis, [0, pi)
  std::array<double, 2> extent{};    // the state's extents (a copy), m
  int age = 0;                       // frames since birth (0 in its first frame)
  int hits = 0, misses = 0;          // measured frames; frames since the last measurement
  int measurement = -1;              // index into this frame's clusters of the one it was updated with, -1: none
  // Its box centre's depth (z) at the end of each of its last face_rate_frames frames, oldest
  // first, each in the ego frame of its own frame: how fast its disparity moves in the camera.
  std::vector<double> recent_depths_m;

  Eigen::Vector2d position() const { return state.head<2>(); }
  Eigen::Vector2d velocity() const { return state.segment<2>(2); }
  double speed_mps() const { return velocity().norm(); }
  // Its speed's standard deviation (along the velocity), m/s; and whether it moves: faster than
  // `moving_mps` and than twice that deviation (the grid's 2-sigma test, for the whole object).
  double speed_sigma_mps() const;
  bool moving(double moving_mps) const { return speed_mps() > moving_mps && speed_mps() > 2.0 * speed_sigma_mps(); }
  // atan2(vz, vx) in [0, 360) while it moves faster than moving_mps, else the box's first axis.
  double orientation_deg(double moving_mps) const;
  std::array<Eigen::Vector2d, 4> corners(double margin = 0) const;  // of its box grown by margin, counter-clockwise
  bool reported() const { return status != TrackStatus::kTentative; }  // confirmed or coasting
};

class ObjectTracker {
 public:
  ObjectTracker(const ObjectConfig& config, const SensorView& view);  // config must pass validate()

  // One frame: the clusters seen (bird's-eye, ego frame of this frame) after the ego moved by
  // `odometry` since the last frame. Returns the live tracks (tentative ones included).
  const std::vector<Track>& step(const std::vector<Cluster>& clusters, const grid::Odometry& odometry);
  const std::vector<Track>& tracks() const { return tracks_; }
  // The feedback to the grid (objects.grid_feedback): the box and velocity of each track that was
  // measured this frame, is confirmed and moves faster than heading_min_speed_mps (Track::moving).
  // (Keeping to tracks measured in confirm_window frames whose heading is known was measured and
  // not taken: crossing's grid speed_mae_all_kmh 3.54 -> 5.59 at 0.6, docs/tracks.md.)
  std::vector<grid::VelocityHint> velocity_hints() const;

 private:
  void predict(Track& track, const grid::Odometry& odometry) const;
  void update(Track& track, const Cluster& cells, double fit_angle, const std::array<bool, 2>& cut_along = {}) const;
  Track start(const Cluster& cells, double fit_angle, double ego_speed_mps) const;  // no id yet
  bool heading_known(const Track& track) const;
  // The disparity noise of its wide head-on faces (ObjectConfig::face_steady_sigma_px), px.
  double wide_face_sigma_px(const Track& track) const;
  // The angle its box axes take with this measurement: the velocity's once its direction is known,
  // else the L-shape fit's.
  double axis_angle_for(const Track& track, double fit_angle) const;
  // How much a turn of its axes widens its extents (turn_axes): objects.turn_extent_noise once its
  // heading is known, 0 while its axes are the L-shape fit's (on a face seen head-on that fit
  // jitters by 10-20 deg from frame to frame, and the extents would be lost: docs/tracks.md).
  double turn_extent_noise(const Track& track) const;
  bool in_view(const Track& track) const;
  // The track's box across its ray (from the camera to its centre), m: the face a view shows.
  double width_across_ray(const Track& track) const;
  // A width a road vehicle's face can have: objects.face_min_width_m up to the widest road vehicle
  // (2.6 m) and merge_margin_m each side.
  bool vehicle_wide(double width_m) const;
  // Whether `track` is a second track on `kept`'s vehicle (objects.merge_vehicle_tracks): both
  // measured this frame, its box smaller than `kept`'s (as small: born later), their velocities
  // within gate_chi2 of each other, and its centre either inside `kept`'s box grown by
  // merge_margin_m, that box a vehicle's (face_min_width_m to the widest road vehicle across), or,
  // `track` measured in fewer than confirm_window frames and both vehicle-wide across the ray, on
  // `kept`'s rays within face_step_m of that box, either way.
  bool on_the_same_vehicle(const Track& track, const Track& kept) const;
  // Drops every track on_the_same_vehicle as another; the kept one takes the dropped one's id,
  // hits and age where it was measured more often.
  void merge_vehicle_tracks();
  // The cells of a measurement an established track is measured with: those inside its predicted
  // box. `cut_along`, when given, says at which ends of its first axis (along its motion: [0] the
  // rear, [1] the front) the object goes on beyond the box.
  Cluster cells_of_track(const Track& track, const Cluster& cells, std::array<bool, 2>* cut_along = nullptr) const;
  // Whether the smear in front of the track's box counts as its own: a box at least
  // objects.face_min_width_m wide across the ray (a vehicle's, not a walker's or a post's).
  bool takes_smear(const Track& track) const;
  // Whether the cells behind its face count as its own (objects.face_step_m): a vehicle seen
  // end-on, new or established.
  bool takes_step(const Track& track) const;
  // Whether merge_fraction of the cells lie inside the box grown by merge_margin_m, or reach it
  // moved towards the camera along their rays by up to face_step_m.
  bool mostly_behind_face(const Track& track, const Cluster& cells) const;
  // How far towards the camera the stereo noise smears a point at p: objects.merge_smear_sigmas
  // sigmas of its depth (z^2 disparity_sigma_px / (b f)), m.
  double smear_reach_m(const Eigen::Vector2d& p) const;

  ObjectConfig config_;
  SensorView view_;
  std::vector<Track> tracks_;
  int next_id_ = 1;
};

// Turns the track's box axes to `angle` (mod pi), keeping which extent lies along which side of the
// object (a turn of more than 45 deg swaps the axes). A turn by theta adds extent_noise times (the
// other extent * sin theta)^2 to each extent's variance: extents measured along the old axes are
// not those along the new ones (docs/tracks.md, "A box whose axes turn").
void turn_axes(Track& track, double angle, double extent_noise);

// The box of a track grown by `margin` contains p (bird's-eye).
bool inside_box(const Track& track, const Eigen::Vector2d& p, double margin);
// ... or contains a point of the segment from p away from the camera (the origin) along its ray,
// `reach_m` long: p may be a point of the box's surface that the stereo noise moved towards the
// camera by up to reach_m. With `away` false the segment runs towards the camera (p moved away
// from it).
bool inside_box_or_its_smear(const Track& track, const Eigen::Vector2d& p, double margin, double reach_m, bool away = true);

}  // namespace pgt::objects
