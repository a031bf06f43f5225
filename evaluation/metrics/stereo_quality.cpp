#include "evaluation/metrics/stereo_quality.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "tracker/stereo/camera_model.h"

namespace pgt::eval {
namespace {

// Summed-area table of a 0/1 grid: window counts in O(1).
class WindowCounter {
 public:
  explicit WindowCounter(const grid::MeasurementGrid& g) : rows_(g.geometry.rows), cols_(g.geometry.cols) {
    sums_.assign(static_cast<std::size_t>((rows_ + 1) * (cols_ + 1)), 0);
    for (int r = 0; r < rows_; ++r) {
      for (int c = 0; c < cols_; ++c) {
        at(r + 1, c + 1) = (g.is_occupied(r, c) ? 1 : 0) + at(r, c + 1) + at(r + 1, c) - at(r, c);
      }
    }
  }
  int count(int r0, int r1, int c0, int c1) const {  // inclusive window, clipped to the grid
    r0 = std::max(r0, 0);
    c0 = std::max(c0, 0);
    r1 = std::min(r1, rows_ - 1);
    c1 = std::min(c1, cols_ - 1);
    if (r0 > r1 || c0 > c1) return 0;
    return at(r1 + 1, c1 + 1) - at(r0, c1 + 1) - at(r1 + 1, c0) + at(r0, c0);
  }

 private:
  int& at(int r, int c) { return sums_[static_cast<std::size_t>(r * (cols_ + 1) + c)]; }
  int at(int r, int c) const { return sums_[static_cast<std::size_t>(r * (cols_ + 1) + c)]; }
  int rows_, cols_;
  std::vector<int> sums_;
};

bool in_view(const grid::MeasurementGrid& g, std::size_t i) { return g.in_view.empty() || g.in_view[i] != 0; }

std::string band_suffix(const RangeBand& band) {
  auto number = [](double v) {
    std::ostringstream s;
    if (v == std::floor(v)) {
      s << static_cast<long long>(v);
    } else {
      s << v;
    }
    return s.str();
  };
  return "_" + number(band.z_min_m) + "_" + number(band.z_max_m) + "m";
}

}  // namespace

MeasurementQuality measurement_quality(const grid::MeasurementGrid& measured, const grid::MeasurementGrid& reference,
                                       const stereo::StereoCamera& camera, const QualityOptions& options) {
  const grid::GridGeometry& g = measured.geometry;
  const grid::GridGeometry& h = reference.geometry;
  if (g.rows != h.rows || g.cols != h.cols || g.cell_size_m != h.cell_size_m || g.z_min_m != h.z_min_m ||
      g.x_min_m != h.x_min_m) {
    throw std::invalid_argument("measurement quality: the measured and reference grids have different geometries");
  }
  const auto cells = static_cast<std::size_t>(g.cell_count());
  if (measured.occupied.size() != cells || reference.occupied.size() != cells ||
      (!measured.in_view.empty() && measured.in_view.size() != cells) ||
      (!reference.in_view.empty() && reference.in_view.size() != cells)) {
    throw std::invalid_argument("measurement quality: a grid's occupied/in_view size differs from its cell count");
  }
  if (!(options.disparity_tolerance_px >= 0.0) || options.min_tolerance_cells < 0) {
    throw std::invalid_argument("measurement quality: disparity_tolerance_px and min_tolerance_cells must be >= 0");
  }
  for (const auto& band : options.bands) {
    if (!(band.z_max_m > band.z_min_m)) throw std::invalid_argument("measurement quality: a range band is empty");
  }
  const WindowCounter measured_windows(measured);
  const WindowCounter reference_windows(reference);
  MeasurementQuality quality;
  for (const auto& band : options.bands) quality.bands.push_back(BandQuality{band});

  for (int row = 0; row < g.rows; ++row) {
    const double z = g.row_centre_z(row);
    BandQuality* band = nullptr;
    for (auto& b : quality.bands) {
      if (z >= b.band.z_min_m && z < b.band.z_max_m) band = &b;
    }
    if (!band) continue;
    const double sigma_z = stereo::depth_sigma_m(camera, z, options.disparity_tolerance_px);  // eq. 15
    const int radius_rows = std::max(options.min_tolerance_cells,
                                     static_cast<int>(std::lround(sigma_z / g.cell_size_m)));
    for (int col = 0; col < g.cols; ++col) {
      const auto i = static_cast<std::size_t>(row * g.cols + col);
      if (!in_view(measured, i) || !in_view(reference, i)) continue;
      const bool m = measured.occupied[i] != 0;
      const bool r = reference.occupied[i] != 0;
      if (!m && !r) continue;
      const double sigma_x = std::abs(g.col_centre_x(col)) * sigma_z / z;  // eq. 16
      const int radius_cols = std::max(options.min_tolerance_cells,
                                       static_cast<int>(std::lround(sigma_x / g.cell_size_m)));
      const int r0 = row - radius_rows, r1 = row + radius_rows, c0 = col - radius_cols, c1 = col + radius_cols;
      if (m) {
        ++band->measured_cells;
        band->measured_matched += reference_windows.count(r0, r1, c0, c1) > 0;
      }
      if (r) {
        ++band->reference_cells;
        band->reference_matched += measured_windows.count(r0, r1, c0, c1) > 0;
      }
    }
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (auto& b : quality.bands) {
    b.precision = b.measured_cells ? static_cast<double>(b.measured_matched) / b.measured_cells : nan;
    b.recall = b.reference_cells ? static_cast<double>(b.reference_matched) / b.reference_cells : nan;
  }
  return quality;
}

std::vector<std::pair<std::string, double>> quality_metrics(const MeasurementQuality& quality) {
  std::vector<std::pair<std::string, double>> metrics;
  for (const auto& b : quality.bands) {
    const std::string suffix = band_suffix(b.band);
    metrics.emplace_back("precision" + suffix, b.precision);
    metrics.emplace_back("recall" + suffix, b.recall);
    metrics.emplace_back("measured_cells" + suffix, b.measured_cells);
    metrics.emplace_back("reference_cells" + suffix, b.reference_cells);
  }
  return metrics;
}

}  // namespace pgt::eval
