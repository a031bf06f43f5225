#pragma once
// Per-cell results of one tracking cycle (paper eq. 1-2 and Fig. 10's speed labels).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "tracker/grid/grid_geometry.h"

namespace pgt::grid {

// Fig. 10: black static, red incoming, blue outgoing, yellow lateral.
enum class SpeedLabel : std::uint8_t { kFree = 0, kStatic, kIncoming, kOutgoing, kLateral };

struct CellEstimates {
  GridGeometry geometry;
  std::vector<float> occupancy;        // eq. 1: N_OC / N_C, in [0, 1]
  std::vector<std::uint16_t> particles;  // N_OC after resampling
  std::vector<float> vx, vz;           // eq. 2: mean particle velocity, m/s, ego axes, ground-relative
  std::vector<float> var_vx, var_vz, cov_vxvz;  // velocity covariance of the cell's particles, (m/s)^2
  std::vector<std::uint8_t> has_velocity;  // 1 when enough (old enough) particles gave the mean
  std::vector<std::uint8_t> dynamic;       // 1 when the 2-sigma rule says the cell moves
  std::vector<SpeedLabel> label;

  void resize(const GridGeometry& g);
  void clear_cells();  // every cell free, no particles, no speed (sizes kept)
  void clear_cell(std::size_t i);  // the same for one cell
};

}  // namespace pgt::grid
