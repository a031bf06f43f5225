#pragma once
// The polar occupancy grid of section VIII.A (Fig. 5c): sectors of constant angular width,
// radial cell depth proportional to the range, so cell size grows with the distance from
// the origin of the ego frame (the camera's foot point).
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "tracker/reconstruction/augmented_point.h"
#include "tracker/reconstruction/reconstruction_config.h"

namespace pgt::recon {

struct PolarGridGeometry {
  float angle_step_deg = 1.0f;
  float half_fov_deg = 60.0f;
  float min_range_m = 1.0f;
  float max_range_m = 60.0f;
  float range_cell_fraction = 0.02f;  // ring k spans [r_k, r_k * (1 + fraction)), r_0 = min_range_m

  static PolarGridGeometry from_config(const ReconstructionConfig& config);

  int sector_count() const;  // along azimuth; sector 0 is the leftmost (azimuth -half_fov)
  int ring_count() const;    // along range; ring 0 is the nearest
  int cell_count() const { return sector_count() * ring_count(); }
  // Azimuth measured from the forward axis, positive to the right: atan2(x, z), degrees.
  std::optional<int> cell_of(float x_m, float z_m) const;  // sector * ring_count() + ring
  float ring_inner_range_m(int ring) const;
  // Bird's-eye-view corners (x, z) of a cell, for drawing grouped-cell panels (Fig. 13-14).
  std::array<Eigen::Vector2f, 4> cell_corners_xz(int cell) const;
};

// Fast binning into the cells of PolarGridGeometry::cell_of (which it must match; the tests
// compare them): one square root, one logarithm and a table look-up on x/z per point
// instead of atan2, with the constants computed once.
class PolarBinner {
 public:
  explicit PolarBinner(const PolarGridGeometry& geometry);
  // Cell index, or -1 outside the grid; range_m receives the bird's-eye range.
  int cell_of(float x_m, float z_m, float& range_m) const;

 private:
  int sectors_, rings_;
  float min_range_m_, max_range_m_, log_min_range_, inv_log_ratio_;
  float tan_min_, inv_tan_step_;   // the table covers tan(azimuth) from tan_min_ in equal steps
  std::vector<float> tan_edges_;   // tan of each sector's left edge, sectors_ + 1 entries
  std::vector<int> sector_table_;  // sector containing the start of each table step
};

enum class CellMotion : std::uint8_t { kUnknown = 0, kStatic, kMoving };

// One occupied polar cell with its points and motion descriptor (Fig. 6b).
struct PolarCell {
  int cell = 0;     // PolarGridGeometry cell index
  int sector = 0;
  int ring = 0;
  int first_point = 0;  // the cell's points are PolarGrid::point_order[first_point .. + point_count)
  int point_count = 0;
  int moving_points = 0;
  int static_points = 0;
  float mean_range_m = 0.0f;  // mean bird's-eye-view range of the points, for depth coherency
  CellMotion motion = CellMotion::kUnknown;
  // Dominant direction: highest peak of the cell's 5° circular histogram (valid when moving).
  float orientation_deg = 0.0f;
  float speed_mps = 0.0f;
};

struct PolarGrid {
  PolarGridGeometry geometry;
  std::vector<PolarCell> cells;     // occupied cells (>= min_points_per_cell), by cell index
  std::vector<int> point_order;     // indices into the augmented points, grouped by cell
  std::vector<int> cell_lookup;     // per geometry cell: index into cells, or -1
};

// Populates the polar grid with the augmented points (first stage of section VIII.A).
PolarGrid build_polar_grid(const std::vector<AugmentedPoint>& points, const ReconstructionConfig& config);

}  // namespace pgt::recon
