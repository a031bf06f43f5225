#pragma once
// Per-object speed and orientation figures from one object's series (docs/outputs.md,
// "metrics.json keys"). Pure: a series in, numbers out (NaN where a figure cannot be
// computed), so each definition is tested on synthetic series with exact answers.
//
// Every figure reads one estimate against the truth, over the frames where the object is visible:
// the grid's (ObjectFrame::grid_speed_mps / grid_orientation_deg: the occupancy-weighted mean
// velocity of the object's ground-truth cells) or the matched object track's (track_speed_mps /
// track_orientation_deg). "10 frames" are 10 consecutive visible frames.
#include "evaluation/metrics/run_record.h"

namespace pgt::eval {

enum class Estimate { kGrid, kTrack };

struct ObjectSpeedFigures {
  // Frames from the first visible frame until the speed is within 2 km/h for 10 frames; over the
  // visible frames from then on, the mean |error| (grid and cuboid).
  double speed_lag_frames, speed_mae_kmh, speed_mae_cuboid_kmh;
  // Frames from the first visible frame until the speed is within 2 km/h and the motion
  // orientation within 5° of the truth's (waived in frames where the truth moves at most
  // `dynamic_speed_mps`) for 10 frames.
  double speed_converge_frames;
  // Mean |speed error| over every visible frame from the second (a velocity needs two
  // observations), convergence included; a frame without an estimate counts as an estimate of
  // 0 km/h (its error is the whole true speed).
  double speed_mae_all_kmh;
  // Mean |motion orientation of the estimate - the truth's|, wrapped to [0, 180], over every visible
  // frame where the truth moves faster than `dynamic_speed_mps` and there is an estimate ...
  double orientation_motion_mae_deg;
  // ... and the same from the convergence on (all such frames when it never converges).
  double orientation_mae_converged_deg;
};

ObjectSpeedFigures object_speed_figures(const ObjectSeries& series, double dynamic_speed_mps,
                                        Estimate estimate = Estimate::kGrid);

// How the object's visible frames were covered by tracks: id_switches counts the frames whose
// matched track differs from the one matched last (CLEAR MOT's mismatches); fragments counts the
// times the coverage resumed after a visible frame without a track.
struct TrackContinuity {
  double id_switches, fragments;
};
TrackContinuity track_continuity(const ObjectSeries& series);

}  // namespace pgt::eval
