#pragma once
// Geometry of the tracking grid (paper section III): a bird's-eye-view Cartesian grid in
// the ego frame, x to the right, z forward, origin on the road below the left camera.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>

namespace pgt::grid {

struct GridGeometry {
  int rows = 400;            // along z, row 0 nearest the camera
  int cols = 128;            // along x, column 0 leftmost
  double cell_size_m = 0.1;  // DX = DZ
  double z_min_m = 0.0;      // z of the near edge of row 0
  double x_min_m = -6.4;     // x of the left edge of column 0

  int cell_count() const { return rows * cols; }
  double z_max_m() const { return z_min_m + rows * cell_size_m; }
  double x_max_m() const { return x_min_m + cols * cell_size_m; }
  double row_centre_z(int row) const { return z_min_m + (row + 0.5) * cell_size_m; }
  double col_centre_x(int col) const { return x_min_m + (col + 0.5) * cell_size_m; }

  bool contains(double x_m, double z_m) const {
    return x_m >= x_min_m && x_m < x_max_m() && z_m >= z_min_m && z_m < z_max_m();
  }
  // Linear cell index (row-major, row = z) of a point, or nullopt outside the grid.
  std::optional<int> cell_of(double x_m, double z_m) const {
    if (!contains(x_m, z_m)) return std::nullopt;
    const int col = std::min(cols - 1, static_cast<int>((x_m - x_min_m) / cell_size_m));
    const int row = std::min(rows - 1, static_cast<int>((z_m - z_min_m) / cell_size_m));
    return row * cols + col;
  }
};

}  // namespace pgt::grid
