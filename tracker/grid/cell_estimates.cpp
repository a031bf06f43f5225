#include "tracker/grid/cell_estimates.h"

namespace pgt::grid {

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
