#pragma once
// Occupancy truth from the actors' true boxes (README "Metric definitions"): the visible-only
// truth (TruthCells, from the rendered depth and ids) counts the body of a car behind its visible
// face as free, so a tracker that fills it in is charged for it. The footprint truth adds every
// cell whose centre lies inside the oriented box (SUMO's length x width, in the ego frame) of an
// actor the camera sees this frame; cells of actors it does not see at all stay unknowable and
// are not added. Eigen and the grid geometry only.
#include <vector>

#include "sim/sim_types.h"
#include "tracker/grid/grid_geometry.h"

namespace pgt::eval {

// Per cell: the key of the actor whose footprint holds the cell centre (the first such actor
// in `actors` order), else 0. Only actors whose key is in `visible_keys` are drawn.
std::vector<int> footprint_cells(const std::vector<sim::Actor>& actors, const std::vector<int>& visible_keys,
                                 const grid::GridGeometry& geometry);

// Whether a point (x right, z forward) lies inside an actor's box in the ego frame; the edges
// count as inside.
bool inside_footprint(const sim::Actor& actor, double x_m, double z_m);

}  // namespace pgt::eval
