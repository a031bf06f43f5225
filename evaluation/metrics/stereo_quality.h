#pragma once
// Evaluation, not tracking: quality of a measured obstacle grid (stereo) against a reference (the ideal sensor):
// obstacle-cell precision and recall per range band.
#include <string>
#include <utility>
#include <vector>

#include "tracker/grid/measurement.h"
#include "tracker/stereo/stereo_config.h"

namespace pgt::eval {

struct RangeBand {
  double z_min_m = 0.0;  // band holds cells whose row centre z is in [z_min_m, z_max_m)
  double z_max_m = 0.0;
};

struct QualityOptions {
  std::vector<RangeBand> bands{{0.0, 10.0}, {10.0, 20.0}, {20.0, 40.0}};
  // A cell matches when the other grid has an obstacle cell within ±max(min_tolerance_cells,
  // round(σ_grid)) rows (z) and columns (x) of it, σ_grid from eqs. 15–17 with σ_d =
  // disparity_tolerance_px. Why half a pixel: SGBM's sub-pixel step locks to whole
  // disparities (measured on the analytic walls: error ≈ round(d) − d, up to ±0.4 px,
  // coherent over a whole fronto-parallel face), so a surface can land anywhere within the
  // depth span of ±0.5 px; and the tracker's measurement model (eq. 18) reads the grid
  // through such a window anyway.
  double disparity_tolerance_px = 0.5;
  int min_tolerance_cells = 1;
};

struct BandQuality {
  RangeBand band;
  int measured_cells = 0;     // occupied in `measured`, in view in both grids
  int reference_cells = 0;    // occupied in `reference`, in view in both grids
  int measured_matched = 0;   // measured cells with a reference obstacle cell in tolerance
  int reference_matched = 0;  // reference cells with a measured obstacle cell in tolerance
  double precision = 0.0;     // measured_matched / measured_cells; NaN when no measured cell
  double recall = 0.0;        // reference_matched / reference_cells; NaN when no reference cell
};

struct MeasurementQuality {
  std::vector<BandQuality> bands;
};

// Throws std::invalid_argument if the two grids' geometries differ or a band is empty.
MeasurementQuality measurement_quality(const grid::MeasurementGrid& measured, const grid::MeasurementGrid& reference,
                                       const stereo::StereoCamera& camera, const QualityOptions& options = {});

// Flat metric names for metrics.json's `measurement.*`: precision_0_10m, recall_0_10m,
// measured_cells_0_10m, reference_cells_0_10m, ... (band limits as integers when whole).
std::vector<std::pair<std::string, double>> quality_metrics(const MeasurementQuality& quality);

}  // namespace pgt::eval
