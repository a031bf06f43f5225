#include "tracker/objects/object_config.h"

namespace pgt::objects {

using params::flag;
using params::number;

const params::ParameterTable<ObjectConfig>& object_parameters() {
  using C = ObjectConfig;
  static const params::ParameterTable<C> table({
      flag("objects.enabled", &C::enabled, "track objects above the grid (docs/tracks.md); false: no tracks"),
      number("objects.cell_m", &C::cell_m, "[0.01, 1]", "m", "bird's-eye lattice the cluster points are binned on"),
      number("objects.fit_step_deg", &C::fit_step_deg, "[0.1, 10]", "deg", "L-shape search step over [0, 90) deg"),
      number("objects.fit_min_distance_m", &C::fit_min_distance_m, "(0, 1]", "m",
             "L-shape fit: a cell scores 1 / its distance to the nearer edge, at least this"),
      number("objects.end_support_cells", &C::end_support_cells, "[0, 20]", "cells",
             "an end of the box: the outermost cell with this many more within 1.5 cells each beyond it"),
      number("objects.face_end_rank_points", &C::face_end_rank_points, "[0, 100000]", "points",
             "a track whose heading is known: an end facing the camera is where this many stereo points "
             "lie at or beyond it; 0: the supported end"),
      number("objects.face_min_width_m", &C::face_min_width_m, "[0, 100]", "m",
             "face_end_rank_points applies to faces at least this wide across the ray ..."),
      number("objects.face_end_max_angle_deg", &C::face_end_max_angle_deg, "[0, 90]", "deg",
             "... on an axis within this of the ray to the box centre (90: every end that faces the camera)"),
      number("objects.disparity_sigma_px", &C::disparity_sigma_px, "(0, 10]", "px",
             "disparity noise of an end (eq. 15-17: depth sigma z^2 sigma_d / (b f))"),
      number("objects.face_disparity_sigma_px", &C::face_disparity_sigma_px, "(0, 10]", "px",
             "disparity noise of an end that faces the camera (a face: the mean of many pixels)"),
      number("objects.face_steady_sigma_px", &C::face_steady_sigma_px, "(0, 10]", "px",
             "a head-on face (heading known, at least face_min_width_m wide) whose disparity holds still: its "
             "disparity noise (SGBM's whole-pixel locking is then a bias) ..."),
      number("objects.face_lock_rate_px", &C::face_lock_rate_px, "[0, 10]", "px/frame",
             "... rising to face_disparity_sigma_px as the face's disparity moves by this a frame (variance "
             "linear in the rate); 0: off"),
      number("objects.face_rate_frames", &C::face_rate_frames, "[2, 100]", "frames",
             "that rate: of the track's own centre depth over this many frames"),
      number("objects.edge_sigma_px", &C::edge_sigma_px, "(0, 10]", "px",
             "image-column noise of an end (across the ray: sigma z sigma_px / f)"),
      number("objects.position_sigma_floor_m", &C::position_sigma_floor_m, "[0, 10]", "m",
             "added in quadrature to every end's position noise"),
      number("objects.view_edge_margin_deg", &C::view_edge_margin_deg, "[0, 10]", "deg",
             "an end this close to an edge of the view is cut by it, not the object's"),
      number("objects.side_view_min_deg", &C::side_view_min_deg, "[0, 45]", "deg",
             "a side seen more obliquely shows neither end along it"),
      params::choice<C, MotionModel>("objects.motion", &C::motion,
                                     {{"cv", MotionModel::kConstantVelocity},
                                      {"ca", MotionModel::kConstantAcceleration},
                                      {"imm", MotionModel::kInteracting},
                                      {"imm_cv_ca", MotionModel::kInteractingVelocityAcceleration}},
                                     "motion model: cv (constant velocity), ca (constant acceleration), imm "
                                     "(interacting multiple models: a steady and a manoeuvring constant velocity) or "
                                     "imm_cv_ca (constant velocity and constant acceleration)"),
      number("objects.accel_sigma_mps2", &C::accel_sigma_mps2, "(0, 100]", "m/s^2",
             "cv: white acceleration noise, per axis"),
      number("objects.imm_steady_accel_sigma_mps2", &C::imm_steady_accel_sigma_mps2, "(0, 100]", "m/s^2",
             "imm: the steady model's white acceleration noise"),
      number("objects.imm_manoeuvre_accel_sigma_mps2", &C::imm_manoeuvre_accel_sigma_mps2, "(0, 100]", "m/s^2",
             "imm: the manoeuvring model's white acceleration noise"),
      number("objects.imm_switch_per_frame", &C::imm_switch_per_frame, "(0, 0.5]", "-",
             "imm: probability of changing model between two frames"),
      number("objects.jerk_sigma_mps3", &C::jerk_sigma_mps3, "(0, 1000]", "m/s^3", "ca: white jerk noise, per axis"),
      number("objects.init_speed_sigma_mps", &C::init_speed_sigma_mps, "(0, 200]", "m/s",
             "a new track's velocity: 0 with this sigma per axis ..."),
      number("objects.init_speed_ego_factor", &C::init_speed_ego_factor, "[0, 10]", "-",
             "... and along the ego's axis sqrt(init_speed_sigma_mps^2 + (this x the ego's speed)^2): traffic on the "
             "ego's road drives at up to about its speed, either way; 0: init_speed_sigma_mps alone"),
      number("objects.init_accel_sigma_mps2", &C::init_accel_sigma_mps2, "(0, 100]", "m/s^2",
             "ca: a new track's acceleration sigma per axis"),
      flag("objects.birth_modes", &C::birth_modes,
           "cv, ca: a new track's velocity is a Gaussian sum (broad at rest, with the ego, against the ego), merged "
           "after confirm_window frames"),
      number("objects.init_mode_sigma_mps", &C::init_mode_sigma_mps, "(0, 100]", "m/s",
             "birth_modes: the sigma per axis of the with-the-ego and against-the-ego modes"),
      number("objects.init_extent_sigma_m", &C::init_extent_sigma_m, "(0, 100]", "m",
             "a new track's extents are its first view's, with this sigma"),
      number("objects.extent_diffusion_m_per_sqrt_s", &C::extent_diffusion_m_per_sqrt_s, "[0, 10]", "m/sqrt(s)",
             "process noise of the extents"),
      number("objects.turn_extent_noise", &C::turn_extent_noise, "[0, 100]", "-",
             "heading known: a turn of the box axes by theta adds this times (the other extent * sin theta)^2 to each "
             "extent's variance; 0: off"),
      number("objects.heading_sigma_max_deg", &C::heading_sigma_max_deg, "(0, 90]", "deg",
             "the box axes follow the velocity once its direction is known to this (1 sigma) ..."),
      number("objects.heading_min_speed_mps", &C::heading_min_speed_mps, "[0, 100]", "m/s", "... and it is faster than this"),
      number("objects.gate_chi2", &C::gate_chi2, "(0, 1000]", "-", "Mahalanobis gate on the measured ends (chi2 at 2 dof, carried to their count)"),
      number("objects.gate_max_m", &C::gate_max_m, "(0, 100]", "m",
             "association never farther than max_speed_mps covers in a frame, plus this"),
      number("objects.max_speed_mps", &C::max_speed_mps, "(0, 200]", "m/s", "the fastest object tracked, over the ground"),
      number("objects.merge_margin_m", &C::merge_margin_m, "[0, 10]", "m",
             "clusters mostly inside a confirmed track's box grown by this are one measurement"),
      number("objects.merge_fraction", &C::merge_fraction, "(0, 1]", "-", "\"mostly\": this share of a cluster's cells"),
      number("objects.merge_smear_sigmas", &C::merge_smear_sigmas, "[0, 10]", "sigma",
             "... a cell also inside if moving it away from the camera along its ray by this many sigmas of its "
             "depth noise takes it into the box (SGBM's smear in front of a face); 0: off"),
      number("objects.face_step_m", &C::face_step_m, "[0, 10]", "m",
             "... and a cluster behind the box of a vehicle seen end-on, on its rays, if moving it towards the "
             "camera by up to this takes it into the box (a bonnet's or a boot's step: the vehicle's farther "
             "face); new tracks of one frame join likewise; 0: off"),
      flag("objects.merge_vehicle_tracks", &C::merge_vehicle_tracks,
           "two tracks of one vehicle, both measured this frame and moving alike (gate_chi2), are merged: the "
           "smaller box goes where its centre is inside a vehicle-sized box, or, young, on a vehicle's face step "
           "(face_step_m); the box kept takes the identity measured longer"),
      number("objects.grid_feedback", &C::grid_feedback, "[0, 1]", "-",
             "share of the particles in a confirmed moving track's box whose velocity is redrawn around the "
             "track's each frame (0: off, the grid stays the paper's)"),
      number("objects.confirm_hits", &C::confirm_hits, "[1, 100]", "frames", "a track is confirmed after this many hits ..."),
      number("objects.confirm_window", &C::confirm_window, "[1, 100]", "frames", "... within this many frames of its birth"),
      number("objects.max_misses", &C::max_misses, "[0, 1000]", "frames", "deleted after this many frames without a measurement"),
      number("objects.min_cluster_cells", &C::min_cluster_cells, "[1, 100000]", "cells",
             "clusters with fewer bird's-eye cells are not measured"),
      number("objects.min_top_m", &C::min_top_m, "[0, 10]", "m",
             "a measurement starts a track only if its highest point is this far above the road or more "
             "(kerbs and road clutter are lower); 0: every measurement may"),
  });
  return table;
}

std::optional<params::ParameterError> validate(const ObjectConfig& c) {
  if (auto error = object_parameters().check(c)) return error;
  if (c.confirm_hits > c.confirm_window)
    return params::ParameterError{"objects.confirm_hits", "must not be above objects.confirm_window"};
  if (c.face_steady_sigma_px > c.face_disparity_sigma_px)
    return params::ParameterError{"objects.face_steady_sigma_px", "must not be above objects.face_disparity_sigma_px"};
  return std::nullopt;
}

}  // namespace pgt::objects
