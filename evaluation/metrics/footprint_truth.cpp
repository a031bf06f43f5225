#include "evaluation/metrics/footprint_truth.h"

#include <algorithm>
#include <cmath>

namespace pgt::eval {

bool inside_footprint(const sim::Actor& a, double x_m, double z_m) {
  // The box's own axes: forward along heading_ego_rad (atan2(dz, dx) in ego axes), then left.
  const double c = std::cos(a.heading_ego_rad), s = std::sin(a.heading_ego_rad);
  const double dx = x_m - a.centre_ego.x(), dz = z_m - a.centre_ego.y();
  const double along = c * dx + s * dz, across = -s * dx + c * dz;
  constexpr double kEps = 1e-9;  // a centre on an edge is inside, whatever the rounding
  return std::abs(along) <= 0.5 * a.length_m + kEps && std::abs(across) <= 0.5 * a.width_m + kEps;
}

std::vector<int> footprint_cells(const std::vector<sim::Actor>& actors, const std::vector<int>& visible_keys,
                                 const grid::GridGeometry& g) {
  std::vector<int> key(static_cast<std::size_t>(g.cell_count()), 0);
  for (const sim::Actor& a : actors) {
    if (std::find(visible_keys.begin(), visible_keys.end(), a.key) == visible_keys.end()) continue;
    // The cells whose centres the box's bounding circle can reach, each tested exactly.
    const double r = 0.5 * std::hypot(a.length_m, a.width_m);
    const int col0 = std::max(0, static_cast<int>(std::floor((a.centre_ego.x() - r - g.x_min_m) / g.cell_size_m)));
    const int col1 = std::min(g.cols - 1, static_cast<int>(std::floor((a.centre_ego.x() + r - g.x_min_m) / g.cell_size_m)));
    const int row0 = std::max(0, static_cast<int>(std::floor((a.centre_ego.y() - r - g.z_min_m) / g.cell_size_m)));
    const int row1 = std::min(g.rows - 1, static_cast<int>(std::floor((a.centre_ego.y() + r - g.z_min_m) / g.cell_size_m)));
    for (int row = row0; row <= row1; ++row)
      for (int col = col0; col <= col1; ++col) {
        auto& k = key[static_cast<std::size_t>(row * g.cols + col)];
        if (k == 0 && inside_footprint(a, g.col_centre_x(col), g.row_centre_z(row))) k = a.key;
      }
  }
  return key;
}

}  // namespace pgt::eval
