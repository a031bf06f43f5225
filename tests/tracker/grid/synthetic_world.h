#pragma once
// Analytical worlds for the tracker tests and benchmarks: boxes in the ego frame turned into a
// raw obstacle grid the way a stereo sensor would see them (visible faces only, depth spread of
// eq. 15), with a seeded generator.
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "tracker/grid/measurement.h"
#include "tracker/grid/measurement_model.h"

namespace pgt::grid::testing {

struct Box {
  double x_m, z_m;            // centre in the ego frame
  double size_x_m, size_z_m;  // axis-aligned extent
};

struct StereoSpread {
  double baseline_m = 0.30, focal_px = 600.0, disparity_sigma_px = 0.25;
  int points_per_metre = 60;  // surface samples per metre of visible face
};

// Marks every cell whose centre lies inside one of the boxes (an ideal sensor).
inline MeasurementGrid ideal_measurement(const GridGeometry& g, const std::vector<Box>& boxes) {
  MeasurementGrid m(g);
  for (int row = 0; row < g.rows; ++row) {
    for (int col = 0; col < g.cols; ++col) {
      const double x = g.col_centre_x(col), z = g.row_centre_z(row);
      for (const Box& b : boxes) {
        if (std::abs(x - b.x_m) <= b.size_x_m / 2 && std::abs(z - b.z_m) <= b.size_z_m / 2) {
          m.occupied[static_cast<std::size_t>(row * g.cols + col)] = 1;
        }
      }
    }
  }
  return m;
}

// Samples the faces of each box that face the camera at the origin (the near face and the side
// towards the optical axis), perturbs each sample's depth by the stereo sigma_z of its range and
// its lateral position by sigma_x (eq. 15-16), and marks the cells the samples fall in.
inline MeasurementGrid stereo_measurement(const GridGeometry& g, const std::vector<Box>& boxes,
                                          const StereoSpread& s, std::mt19937& rng) {
  MeasurementGrid m(g);
  std::normal_distribution<double> unit(0.0, 1.0);
  auto mark = [&](double x, double z) {
    const double sz = stereo_sigma_z(z, s.baseline_m, s.focal_px, s.disparity_sigma_px);
    const double zn = z + sz * unit(rng);
    const double xn = x * zn / z;  // the pixel's ray is kept: lateral error follows depth error (eq. 16)
    if (auto cell = g.cell_of(xn, zn)) m.occupied[static_cast<std::size_t>(*cell)] = 1;
  };
  for (const Box& b : boxes) {
    const double near_z = b.z_m - b.size_z_m / 2;
    if (near_z <= 0.5) continue;
    const int n_near = std::max(2, static_cast<int>(b.size_x_m * s.points_per_metre));
    for (int k = 0; k < n_near; ++k) {
      mark(b.x_m - b.size_x_m / 2 + b.size_x_m * (k + 0.5) / n_near, near_z);
    }
    // The side towards the optical axis is visible when the box is off-axis.
    const double side_x = b.x_m > 0 ? b.x_m - b.size_x_m / 2 : b.x_m + b.size_x_m / 2;
    if (std::abs(b.x_m) > b.size_x_m / 2) {
      const int n_side = std::max(2, static_cast<int>(b.size_z_m * s.points_per_metre));
      for (int k = 0; k < n_side; ++k) mark(side_x, near_z + b.size_z_m * (k + 0.5) / n_side);
    }
  }
  return m;
}

}  // namespace pgt::grid::testing
