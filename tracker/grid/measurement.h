#pragma once
// The tracker's input: the raw obstacle grid of one frame (paper section VI) and which
// cells the camera can observe at all. Plain data, filled by tracker/stereo or by tests.
#include <cstdint>
#include <vector>

#include "tracker/grid/grid_geometry.h"

namespace pgt::grid {

struct MeasurementGrid {
  GridGeometry geometry;
  // 1 where the elevation map found an obstacle cell, 0 elsewhere; row-major, size cell_count().
  std::vector<std::uint8_t> occupied;
  // 1 where the cell lies inside the camera's field of view and range (the journal version's
  // visibility model); empty means every cell is in view.
  std::vector<std::uint8_t> in_view;

  explicit MeasurementGrid(const GridGeometry& g = {})
      : geometry(g), occupied(static_cast<std::size_t>(g.cell_count()), 0) {}
  bool is_occupied(int row, int col) const { return occupied[static_cast<std::size_t>(row * geometry.cols + col)] != 0; }
};

}  // namespace pgt::grid
