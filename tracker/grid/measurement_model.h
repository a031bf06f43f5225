#pragma once
// The forward sensor model (paper section VI, eq. 15-19) and the journal version's visibility
// and distance cues: from the raw obstacle grid to the per-cell weights of the occupied and the
// free hypotheses (eq. 9-10).
#include <cstdint>
#include <vector>

#include "tracker/grid/measurement.h"
#include "tracker/grid/tracker_config.h"

namespace pgt::grid {

// Eq. 15: depth uncertainty of a rectified stereo pair, metres.
inline double stereo_sigma_z(double z_m, double baseline_m, double focal_px, double disparity_sigma_px) {
  return z_m * z_m * disparity_sigma_px / (baseline_m * focal_px);
}
// Eq. 16: lateral uncertainty, metres (|x| so that it is a spread on both sides of the axis).
inline double stereo_sigma_x(double x_m, double z_m, double sigma_z_m) {
  return z_m > 0.0 ? std::abs(x_m) * sigma_z_m / z_m : 0.0;
}

// Nearest raw-occupied cell of every cell, by two raster passes over the 8-neighbourhood
// (8SSEDT): each cell keeps the row/column of the nearest obstacle cell found so far, which
// gives the per-axis distances of the journal's distance cue. Cells with no obstacle anywhere
// get row and column -1.
void nearest_obstacle_transform(const MeasurementGrid& measurement, std::vector<std::int16_t>& nearest_row,
                                std::vector<std::int16_t>& nearest_col);
// The same with the working arrays kept by the caller between frames (no allocation).
struct NearestObstacleScratch {
  std::vector<std::int32_t> site, dist2;  // padded grid: packed nearest site, its squared distance
  std::vector<std::uint64_t> flags;       // one row's sweep starts
};
void nearest_obstacle_transform(const MeasurementGrid& measurement, std::vector<std::int16_t>& nearest_row,
                                std::vector<std::int16_t>& nearest_col, NearestObstacleScratch& scratch);

struct MeasurementWeights {
  std::vector<float> p_occupied;      // eq. 18: density of raw obstacle cells around the cell
  std::vector<float> p_distance;      // journal: Gaussian of the distance to the nearest obstacle cell
  std::vector<float> w_occupied;      // eq. 9, after both cues, clamping and visibility
  std::vector<float> w_free;          // eq. 10
  std::vector<std::uint8_t> observable;  // 0: out of view or obstructed (w = 0.5 / 0.5)
};

class MeasurementModel {
 public:
  explicit MeasurementModel(const TrackerConfig& config);

  // Eq. 17: the cell's uncertainty in cells, and the integer half-sizes of its eq. 18 window.
  float sigma_row(int cell) const { return sigma_row_[static_cast<std::size_t>(cell)]; }
  float sigma_col(int cell) const { return sigma_col_[static_cast<std::size_t>(cell)]; }
  int half_rows(int cell) const { return half_rows_[static_cast<std::size_t>(cell)]; }
  int half_cols(int cell) const { return half_cols_[static_cast<std::size_t>(cell)]; }

  // Fills out (resized as needed) for the cells of the measurement's grid, which must have the
  // configured geometry. Constant time per cell (cumulative column counts for eq. 18, a two-pass
  // nearest-cell transform for the distance cue, one polar scan for occlusion), row by row.
  // With cell_start (cell_count + 1 offsets of a population sorted by cell), only cells holding
  // particles or a raw obstacle are weighted, the ones a tracking cycle reads; the others are left
  // at p = 0, w_occupied = w_free = 0.5, observable = 1 (assuming that the caller, when it passes
  // the same out again, did not write to it in between).
  void compute(const MeasurementGrid& measurement, MeasurementWeights& out,
               const std::uint32_t* cell_start = nullptr);

 private:
  TrackerConfig config_;
  std::vector<float> sigma_row_, sigma_col_, range_m_;
  std::vector<std::int16_t> half_rows_, half_cols_;
  // The distance cue's per-axis spreads (the column one per cell, the row one per row) and the
  // occlusion margin (per row).
  std::vector<float> distance_sigma_row_, distance_sigma_col_, occlusion_margin_m_;
  std::vector<std::int32_t> bin_, bin_lo_, bin_hi_;
  int bin_count_ = 0;
  // Per-frame scratch, kept to avoid allocations.
  std::vector<std::int32_t> cumulative_;  // eq. 18: occupied cells above each cell, per column
  NearestObstacleScratch nearest_scratch_;
  std::vector<std::uint8_t> row_needed_;
  std::vector<std::int32_t> row_scratch_;
  std::vector<float> row_hit_m_;
  std::vector<std::uint8_t> all_in_view_;
  // The last call's output: called again with it (unchanged by the caller), only the rows where
  // it weighted a cell are reset instead of the whole grid.
  std::vector<std::uint8_t> row_written_;
  const MeasurementWeights* last_out_ = nullptr;
  const float* last_data_ = nullptr;
  std::vector<float> first_hit_m_;
};

}  // namespace pgt::grid
