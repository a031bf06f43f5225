#pragma once
// Second stage of section VIII.A: labelling the polar grid by vicinity and motion (Fig. 7).
#include <vector>

#include "tracker/reconstruction/polar_grid.h"
#include "tracker/reconstruction/reconstruction_config.h"

namespace pgt::recon {

// The motion signature of a cell, or of a partially built obstacle.
struct MotionSignature {
  CellMotion motion = CellMotion::kUnknown;
  float orientation_deg = 0.0f;  // valid when moving
  float speed_mps = 0.0f;        // valid when moving
};

// Fig. 7's decision, for a candidate cell already known to be in the obstacle's vicinity:
//  (a) neither moves (static or unknown, any mix)   -> join on vicinity alone;
//  (b) exactly one moves -> join when the other side is kUnknown and join_unknown_with_moving
//      (missing information does not contradict motion: fringe cells whose particles are
//      too young), or when it is kStatic and join_static_with_moving (off by default: a
//      measured static cell beside a moving one is a different object, e.g. a pedestrian
//      walking past a parked car);
//  (c) both move -> join when the orientations differ by less than
//      max_orientation_difference_deg and the speeds by less than
//      max_speed_difference_fraction of the larger (the journal version: 30°, 30%).
// With use_motion false every vicinity candidate joins (Fig. 13).
bool may_join(const MotionSignature& obstacle, const MotionSignature& candidate,
              const ReconstructionConfig& config);

// Depth coherency: two cells are neighbours when their sector and ring indices differ by at
// most neighbour_reach_cells and their mean point ranges by at most
// max(max_depth_gap_m, max_depth_gap_fraction * range).
bool are_neighbours(const PolarCell& a, const PolarCell& b, const ReconstructionConfig& config);

struct Labelling {
  std::vector<int> cell_label;  // per PolarGrid::cells entry: obstacle index, from 0
  int obstacle_count = 0;
};

// Region growing from seed cells (moving cells first, then the others, each by decreasing
// point count, so a moving object claims its unknown fringe before a static neighbour
// does). A candidate is compared with the obstacle's running signature, which is updated as
// each cell joins: point-weighted circular mean orientation and mean speed of its moving
// cells; the obstacle moves once it holds a moving cell, is static when it holds a static
// cell and no moving one, unknown otherwise.
Labelling label_cells(const PolarGrid& grid, const ReconstructionConfig& config);

}  // namespace pgt::recon
