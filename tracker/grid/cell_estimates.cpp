#include "tracker/grid/cell_estimates.h"

#include <algorithm>

namespace pgt::grid {

void CellEstimates::clear_cells() {
  std::fill(occupancy.begin(), occupancy.end(), 0.0f);
  std::fill(particles.begin(), particles.end(), std::uint16_t{0});
  std::fill(vx.begin(), vx.end(), 0.0f);
  std::fill(vz.begin(), vz.end(), 0.0f);
  std::fill(var_vx.begin(), var_vx.end(), 0.0f);
  std::fill(var_vz.begin(), var_vz.end(), 0.0f);
  std::fill(cov_vxvz.begin(), cov_vxvz.end(), 0.0f);
  std::fill(has_velocity.begin(), has_velocity.end(), std::uint8_t{0});
  std::fill(dynamic.begin(), dynamic.end(), std::uint8_t{0});
  std::fill(label.begin(), label.end(), SpeedLabel::kFree);
}

void CellEstimates::clear_cell(std::size_t i) {
  occupancy[i] = 0.0f;
  particles[i] = 0;
  vx[i] = vz[i] = 0.0f;
  var_vx[i] = var_vz[i] = cov_vxvz[i] = 0.0f;
  has_velocity[i] = 0;
  dynamic[i] = 0;
  label[i] = SpeedLabel::kFree;
}

void CellEstimates::resize(const GridGeometry& g) {
  geometry = g;
  const auto n = static_cast<std::size_t>(g.cell_count());
  occupancy.assign(n, 0.0f);
  particles.assign(n, 0);
  vx.assign(n, 0.0f);
  vz.assign(n, 0.0f);
  var_vx.assign(n, 0.0f);
  var_vz.assign(n, 0.0f);
  cov_vxvz.assign(n, 0.0f);
  has_velocity.assign(n, 0);
  dynamic.assign(n, 0);
  label.assign(n, SpeedLabel::kFree);
}

}  // namespace pgt::grid
