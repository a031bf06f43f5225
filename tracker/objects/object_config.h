#pragma once
// Parameters of the object layer (tracker/objects/, beyond the paper: docs/tracks.md). Every field
// has a default; units are in the names. Each field is declared once more, with key, range, unit
// and doc, in object_parameters(): `--set objects.<field>`, the scenario's `objects:` block,
// validation and `pgt params objects.` read it.
#include <optional>

#include "params/parameter_table.h"

namespace pgt::objects {

enum class MotionModel {
  kConstantVelocity,      // x = (px, pz, vx, vz): white-noise acceleration
  kConstantAcceleration,  // x = (px, pz, vx, vz, ax, az): white-noise jerk
  kInteracting,           // IMM of two constant-velocity models: steady (low noise) and manoeuvring (high)
  // IMM of constant velocity (accel_sigma_mps2) and constant acceleration (jerk_sigma_mps3), in the
  // constant-acceleration state; the constant-velocity model holds its acceleration at 0.
  kInteractingVelocityAcceleration,
};

struct ObjectConfig {
  bool enabled = true;  // false: no object tracks (and no track metrics)

  // --- Measurement: the box of a cluster's bird's-eye points and its reference point.
  double cell_m = 0.1;                // points are binned on this bird's-eye lattice before fitting
  // L-shape search step over [0, 90) deg, refined to a fifth of it. Measured over seeds 1-5 against
  // 1 deg: oncoming's track.speed_mae_all_kmh 11.0 -> 7.7 and its id switches 2 -> 0, urban_mixed
  // in_1/in_2 track.speed_mae_kmh 4.7/10.2 -> 1.2/1.0; crossing 1.96 -> 2.01 (docs/tracks.md).
  double fit_step_deg = 2.0;
  // The L-shape fit's closeness criterion scores a cell 1 / its distance to the nearer edge, taken
  // as at least this. Zhang et al.'s 0.01 m is lidar's. On the 0.1 m lattice of stereo points 0.15
  // finds the crossing cars' L to 3-5 deg instead of 17-29 (median, seed 1), but the tracks it
  // gives pass 42 of the 54 object-layer checks against 43 over seeds 1-5, 44 with
  // heading_sigma_max_deg 12.5 at a cost on the whole suite (docs/tracks.md, "The L-shape fit's
  // floor distance").
  double fit_min_distance_m = 0.01;
  int end_support_cells = 2;          // an end of the box: the outermost cell with this many more cells close beyond it
  // A face's end, once the track's heading is known: an end that faces the camera, on an axis within
  // face_end_max_angle_deg of the ray, is taken where this many of the cluster's stereo points lie at or beyond it
  // (the few points SGBM puts in front of a face are skipped); 0: the supported end above. Measured
  // over seeds 1-5 against 0 (docs/tracks.md, "A face's end"): follow_leader's track.speed_lag_frames
  // 8 -> 5 and crossing's orientation 1.49 -> 0.95 deg; the highway's tracks.mota 0.87 -> 0.85.
  int face_end_rank_points = 25;
  // ... and only on a face at least this wide across the ray (a vehicle's; a walker's or a post's is
  // narrower): without it a standing walker's track in urban_mixed was lost and retaken 3 times
  // (0-6 over seeds 1-5; never at 0 points or with this width).
  double face_min_width_m = 1.0;
  // ... on an axis within this of the ray to the box centre. 20 deg (faces seen head-on) until the
  // oblique faces were measured: their ends are the edge of a smear along the ray as well (SGBM's
  // disparity tails, 1 px is 2.2 m of depth at 20 m). Measured over seeds 1-5 (docs/tracks.md, "A
  // face's end"): 47 of the 54 object-layer checks against 46 at 20 deg, crossing_225deg's
  // orientation 1.59 -> 0.95 deg; on the 120 crossing cases the mean track.speed_mae_all_kmh 3.30 -> 3.23.
  double face_end_max_angle_deg = 90.0;
  // Stereo noise of one end (eq. 15-17 of the paper): depth sigma z^2 sigma_d / (b f), lateral z sigma_px / f.
  double disparity_sigma_px = 1.0;  // measured: 0.25 px made the tracks follow the noise (docs/tracks.md)
  double face_disparity_sigma_px = 1.0;  // an end that faces the camera
  // A head-on face of a track whose heading is known (on a face at least face_min_width_m wide)
  // whose disparity holds still: SGBM locks a face's disparity to whole pixels, an error fixed by
  // the true disparity, so while that disparity holds the error is a bias of the position and none
  // of the velocity. Its noise is this at a still disparity and face_disparity_sigma_px once the
  // face's disparity moves by face_lock_rate_px a frame (variance linear in between), the rate taken
  // from the track's own centre depth over its last face_rate_frames frames (its predicted velocity
  // lags a ramp, and the lag alone would read as motion). Measured over seeds 1-5 against off
  // (docs/tracks.md, "A face that holds its disparity"): follow_leader's track.speed_mae_kmh 1.35
  // -> 0.52 km/h, the highway ahead's lag 14 -> 9 frames; cut_in 0.89 -> 0.94 km/h.
  double face_steady_sigma_px = 0.1;
  double face_lock_rate_px = 0.1;  // px per frame; 0: off (face_disparity_sigma_px always)
  int face_rate_frames = 10;
  double edge_sigma_px = 1.0;       // lateral: the image column where the object's silhouette ends
  double position_sigma_floor_m = 0.05;        // added in quadrature to every end's noise
  // An end whose points come this close to an edge of the sensor's view (SensorView) is cut by it.
  double view_edge_margin_deg = 1.5;
  double side_view_min_deg = 6.0;  // a side seen more obliquely than this shows neither end along it

  // --- Motion (Kalman filter in the ego frame; ego motion compensated exactly).
  MotionModel motion = MotionModel::kConstantVelocity;  // measured against imm and ca (docs/tracks.md)
  double accel_sigma_mps2 = 2.0;   // constant velocity: white acceleration density
  double imm_steady_accel_sigma_mps2 = 0.5;     // IMM: the steady model's acceleration noise ...
  double imm_manoeuvre_accel_sigma_mps2 = 3.0;  // ... and the manoeuvring model's
  double imm_switch_per_frame = 0.05;           // probability of changing model between two frames
  double jerk_sigma_mps3 = 4.0;    // constant acceleration: white jerk density
  // A new track's velocity: 0 with this sigma per axis. 40 was measured (seeds 1-5): highway's
  // ahead lag 19 -> 10 frames and crossing's track.speed_mae_all_kmh 1.43 -> 1.19, but urban_mixed's
  // in_2 track.speed_mae_kmh 0.97 -> 12.1, oncoming's 7.6 -> 9.1 and cut_in's tracks.mota 0.95 -> 0.90.
  // 30 was measured with face_end_rank_points (docs/tracks.md, "A new track"): oncoming 7.7 -> 5.5
  // and the highway ahead's lag 14 -> 9, but urban_mixed's standing walker lost and retaken 4 times.
  double init_speed_sigma_mps = 20.0;
  // ... and along the ego's axis, sqrt(init_speed_sigma_mps^2 + (this x the ego's speed)^2): the
  // traffic on the ego's road drives along it at up to about the ego's speed, either way, and a car
  // keeping pace with a fast ego stands still in the ego frame, its ground speed known only through
  // the ego's motion, against the depth noise. Measured over seeds 1-5 (docs/tracks.md, "The
  // velocity's spread along the ego's road"): at 2, SUMO's highway and ramp 0.70 -> 0.87 MOTA by
  // mean, the five urban configurations 0.878 -> 0.886; 1, 1.5 and 3 also measured. A standing ego
  // is unchanged.
  double init_speed_ego_factor = 2.0;
  double init_accel_sigma_mps2 = 3.0;  // ... and its acceleration (constant acceleration)
  // With birth_modes (cv and ca only), a new track's velocity is a Gaussian sum instead, while the
  // ego moves faster than init_mode_sigma_mps: the broad prior at rest (init_speed_sigma_mps),
  // moving with the ego and moving against it (init_mode_sigma_mps per axis), equally likely. Each
  // is updated and weighed by its likelihood, and they are merged into one after confirm_window
  // frames: road traffic mostly drives along the ego's road, at speeds the broad prior reaches
  // slowly. Off: measured over seeds 1-5 (docs/tracks.md, "Velocity modes at birth"), the
  // highway's lags and urban_mixed's MOTA gain, crossing traffic seen from a moving ego loses.
  bool birth_modes = false;
  double init_mode_sigma_mps = 3.0;
  // The extents along the box axes are in the state too: a new track's are its first view's, with
  // this sigma (a view is a lower bound of the object), and they may change by this per sqrt(s).
  double init_extent_sigma_m = 1.5;
  double extent_diffusion_m_per_sqrt_s = 0.05;
  // A turn of the box axes by theta, once the heading is known, adds this times (the other extent
  // * sin theta)^2 to each extent's variance (turn_axes): the extents a young track measured along
  // its L-shape axes are forgotten as fast as the velocity's axes show them wrong. Measured over
  // seeds 1-5 (docs/tracks.md, "A box whose axes turn"): 46 of the 54 object-layer checks against
  // 45 at 0, crossing_45deg's orientation 1.63 -> 0.81 deg; 0.5 and 2 measured too.
  double turn_extent_noise = 1.0;
  // Heading of the box axes follows the velocity once its direction is known to this (1 sigma) ...
  // The L-shape fit of a car seen from its side is off by 10-17 deg (median over seed 1's crossing
  // cars; 1 deg for cars seen along the ray), so the velocity is the better axis from about there.
  // Measured over seeds 1-5 (with the birth of docs/tracks.md, "A new track"): 43 of the 54
  // object-layer checks, against 40 at 10 deg, 41 at 12.5 and 42 at 20; the crossing family's
  // track.speed_mae_all_kmh summed over its 21 headings and speeds (seed 1) 70.4 km/h, against 73.9
  // at 12.5 and 80.7 at 20 (180 deg at 60 km/h: 3.0 against 12.1, its track lost on a heading 8 deg
  // off); urban_mixed's tracks.mota 0.27 against 0.38 at 10 (0.15-0.47 from seed to seed).
  double heading_sigma_max_deg = 15.0;
  double heading_min_speed_mps = 1.0;  // ... and the track moves faster than this

  // --- Association.
  double gate_chi2 = 13.8;      // Mahalanobis gate on the measured ends (chi2 at 2 dof, 99.9 %, carried to their count)
  // and never farther than the fastest traffic goes in a frame, plus this (m)
  double gate_max_m = 1.0;
  double max_speed_mps = 60.0;  // the fastest object tracked (over the ground, either way: 216 km/h)
  double merge_margin_m = 0.5;  // clusters mostly inside a confirmed track's box grown by this are one measurement
  double merge_fraction = 0.5;  // "mostly": this share of the cluster's cells
  // ... where a cell in front of a box at least face_min_width_m wide across the ray (a vehicle's)
  // also counts as inside if moving it away from the camera along its ray by up to this many
  // sigmas of its depth noise (z^2 disparity_sigma_px / (b f)) takes it into that box: SGBM smears
  // a face along the ray, and the points it puts in front of the face are the face's. A box that
  // holds enough of a cluster itself still owns it first. The same test keeps such points from
  // starting a track inside an established one. Measured over seeds 1-5 against 0 (docs/tracks.md,
  // "A face's smear"): the highway's oncoming car 57.7 -> 38.6 km/h (its measured floor),
  // urban_mixed's MOTA 0.39 -> 0.54, the 120 crossing cases' id switches 9 -> 5; 47 of the 54
  // object-layer checks as before.
  double merge_smear_sigmas = 1.0;
  // A vehicle's faces step back: its bumper stands in front of its windscreen by the bonnet, its
  // rear in front of its rear window by the boot (the bench's cars: 1.4 and 0.65 m on a 4.5 m car),
  // and the reconstruction cuts the two faces apart. A cluster behind the box of a vehicle seen
  // end-on (its motion within 20 deg of the ray, its face across the ray face_min_width_m to 3.6 m
  // wide), on the box's rays, counts as inside it if moving it towards the camera along its ray by
  // up to this takes it into the box grown by merge_margin_m; the box must be established (as for
  // cells_of_track) or new: the new tracks of one frame join likewise, nearest first. Measured on
  // SUMO's configurations over seeds 1-5 against 0 (docs/tracks.md, "A vehicle's stepped faces"):
  // MOTA 0.755 -> 0.840 on grid6, 0.870 -> 0.933 on corridor, 0.663 -> 0.735 on A10KW; urban_mixed's
  // in_2 keeps one track (48 of the 54 object-layer checks). 0: off.
  double face_step_m = 1.5;
  // Two tracks of one vehicle are merged: a track whose box is smaller than another's, both measured
  // this frame, their velocities within gate_chi2 of each other, is dropped where its centre lies
  // inside the other box grown by merge_margin_m, that box at least face_min_width_m and at most the
  // widest road vehicle across, or, a young track (measured in fewer than confirm_window frames),
  // on the other box's rays within face_step_m of it, either way, both faces vehicle-wide across
  // the ray. The box kept takes the dropped track's id where that was measured more often. It
  // catches the faces the births above did not join (an ego departing behind a car sees its rear
  // window, then its bumper in front of it) and a vehicle's fragment tracked beside its whole box.
  // Measured on SUMO's configurations over seeds 1-5 against off (docs/tracks.md, "Two tracks of one
  // vehicle"): by mean over the 25 runs MOTA 0.865 -> 0.878, false tracks 0.096 -> 0.071 a frame, id
  // switches 91 -> 82; grid6's median MOTA 0.840 -> 0.908; the suite's 48 object-layer checks.
  bool merge_vehicle_tracks = true;

  // --- Feedback to the grid (beyond the paper's grid; off by default, so the grid's estimates stay
  // the paper's): this share of the particles inside a confirmed, measured, moving track's box has
  // its velocity redrawn around the track's each frame (ParticleGrid::steer).
  double grid_feedback = 0.0;

  // --- Life cycle.
  // Confirmed after this many hits ... Measured over seeds 1-5 against 3: crossing's
  // track.speed_mae_all_kmh 2.01 -> 1.43 (its second visible frame had no track), cut_in's
  // 1.20 -> 1.05, tracks.mota up on crossing, cut_in, oncoming, follow_leader, down 0.02 on highway
  // (false tracks 0.12 -> 0.17 per frame) and 0.01 on urban_mixed (docs/tracks.md).
  int confirm_hits = 2;
  int confirm_window = 5;       // ... within this many frames of its birth
  int max_misses = 5;           // deleted after this many frames without a measurement
  int min_cluster_cells = 3;    // clusters with fewer bird's-eye cells are not measured
  // A measurement starts a track only if its highest point is at least this above the road (the
  // ego frame's y, as the reconstruction's heights). Kerbs, the raised sidewalk and road clutter
  // that pass the obstacle test stay below it (0.21-0.33 m on urban_mixed's sidewalk beside the
  // image's right edge, patches that hold their place in the image and so read the ego's speed);
  // a walker, a cyclist or a car is taller. Such low clusters still measure the tracks they
  // belong to. Measured over seeds 1-5 against 0 (docs/tracks.md, "Too low to be a road user"):
  // urban_mixed's false tracks 1.22 -> 0.84 a frame, the highway's 0.10 -> 0.01, the object-layer
  // checks as they were (47 of 54).
  double min_top_m = 0.5;
};

// What the sensor is, as the pipeline derives it from the camera and the stereo front end: not
// parameters of the object layer, so not in its table.
struct SensorView {
  double baseline_m = 0.30, focal_px = 600.0;
  // The wedge x/z in [tan_left, tan_right] of the left camera with depth (SGBM gives none in the
  // image's first num_disparities columns), and the farthest range a point is used at.
  double tan_left = -0.4267, tan_right = 0.5333;
  // The image's own left edge (at or left of tan_left): an established track whose box has left the
  // depth wedge but not the image coasts there (the camera still sees the object, without depth)
  // until it leaves the image or misses too often.
  double tan_image_left = -0.5325;
  double max_range_m = 60.0;
};

// Every settable key, "objects.<field>".
const params::ParameterTable<ObjectConfig>& object_parameters();

// nullopt when valid: every field in its declared range, then the rules between fields.
std::optional<params::ParameterError> validate(const ObjectConfig& config);

}  // namespace pgt::objects
