#pragma once
// Per-object speed and orientation figures from one object's series (DESIGN.md §5 definitions,
// README "Metric definitions"). Pure: a series in, numbers out (NaN where a figure cannot be
// computed), so each definition is tested on synthetic series with exact answers.
//
// Every figure reads the grid estimate (ObjectFrame::grid_speed_mps / grid_orientation_deg: the
// occupancy-weighted mean velocity of the object's ground-truth cells) against the truth, over the
// frames where the object is visible; "10 frames" are 10 consecutive visible frames.
#include "evaluation/metrics/run_record.h"

namespace pgt::eval {

struct ObjectSpeedFigures {
  // Frames from the first visible frame until the speed is within 2 km/h for 10 frames; over the
  // visible frames from then on, the mean |error| (grid and cuboid).
  double speed_lag_frames, speed_mae_kmh, speed_mae_cuboid_kmh;
  // Frames from the first visible frame until the speed is within 2 km/h and the motion
  // orientation within 5° of the truth's (waived in frames where the truth moves at most
  // `dynamic_speed_mps`) for 10 frames.
  double speed_converge_frames;
  // Mean |speed error| over every visible frame, convergence included; a visible frame without a
  // grid estimate (no cell of the object has a velocity) counts as an estimate of 0 km/h.
  double speed_mae_all_kmh;
  // Mean |atan2(vz, vx) of the grid velocity - the truth's motion orientation|, wrapped to
  // [0, 180], over every visible frame where the truth moves faster than `dynamic_speed_mps` and the
  // grid has an estimate.
  double orientation_motion_mae_deg;
};

ObjectSpeedFigures object_speed_figures(const ObjectSeries& series, double dynamic_speed_mps);

}  // namespace pgt::eval
