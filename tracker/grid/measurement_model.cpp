#include "tracker/grid/measurement_model.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace pgt::grid {
namespace {

constexpr double kPi = 3.14159265358979323846;

}  // namespace

void nearest_obstacle_transform(const MeasurementGrid& m, std::vector<std::int16_t>& nr,
                                std::vector<std::int16_t>& nc) {
  NearestObstacleScratch scratch;
  nearest_obstacle_transform(m, nr, nc, scratch);
}

void nearest_obstacle_transform(const MeasurementGrid& m, std::vector<std::int16_t>& nr,
                                std::vector<std::int16_t>& nc, NearestObstacleScratch& scratch) {
  const int rows = m.geometry.rows, cols = m.geometry.cols;
  // Padded by one cell of "no obstacle" so that the raster passes need no bounds checks. Each
  // entry holds the nearest obstacle found so far (row, col) and its squared distance; "none" is
  // a far-away sentinel site, farther than any real obstacle, so that relaxing needs no test for
  // it and compiles to conditional moves (a branch here mispredicts at every obstacle edge).
  // (32-bit distances: the sentinel's stay below 2^31 for rows + cols below 16000.)
  if (rows + cols >= 16000) throw std::invalid_argument("nearest_obstacle_transform: grid too large");
  const std::int32_t kNone = -(rows + cols + 1);
  const int stride = cols + 2;
  const auto padded = static_cast<std::size_t>((rows + 2) * stride);
  std::vector<std::int32_t>& site_row = scratch.site_row;
  std::vector<std::int32_t>& site_col = scratch.site_col;
  std::vector<std::int32_t>& dist2 = scratch.dist2;
  site_row.assign(padded, kNone);
  site_col.assign(padded, kNone);
  dist2.resize(padded);
  for (int r = -1; r <= rows; ++r)
    for (int c = -1; c <= cols; ++c) {
      const auto i = static_cast<std::size_t>((r + 1) * stride + c + 1);
      const bool obstacle = r >= 0 && r < rows && c >= 0 && c < cols && m.occupied[static_cast<std::size_t>(r * cols + c)];
      if (obstacle) {
        site_row[i] = r;
        site_col[i] = c;
      }
      dist2[i] = (r - site_row[i]) * (r - site_row[i]) + (c - site_col[i]) * (c - site_col[i]);
    }
  std::int32_t* sr = site_row.data();
  std::int32_t* sc = site_col.data();
  std::int32_t* d2 = dist2.data();
  // Take the neighbour's site when it is strictly nearer (the first found wins ties).
  auto relax = [&](std::size_t i, int r, int c, std::size_t from) {
    const std::int32_t dr = r - sr[from], dc = c - sc[from];
    const std::int32_t d = dr * dr + dc * dc;
    const bool nearer = d < d2[i];
    sr[i] = nearer ? sr[from] : sr[i];
    sc[i] = nearer ? sc[from] : sc[i];
    d2[i] = nearer ? d : d2[i];
  };
  const auto s = static_cast<std::size_t>(stride);
  for (int r = 0; r < rows; ++r) {
    const auto row = static_cast<std::size_t>((r + 1) * stride + 1);
    for (int c = 0; c < cols; ++c) {
      const std::size_t i = row + static_cast<std::size_t>(c);
      relax(i, r, c, i - s - 1);
      relax(i, r, c, i - s);
      relax(i, r, c, i - s + 1);
      relax(i, r, c, i - 1);
    }
    for (int c = cols - 1; c >= 0; --c) relax(row + static_cast<std::size_t>(c), r, c, row + static_cast<std::size_t>(c) + 1);
  }
  for (int r = rows - 1; r >= 0; --r) {
    const auto row = static_cast<std::size_t>((r + 1) * stride + 1);
    for (int c = cols - 1; c >= 0; --c) {
      const std::size_t i = row + static_cast<std::size_t>(c);
      relax(i, r, c, i + s + 1);
      relax(i, r, c, i + s);
      relax(i, r, c, i + s - 1);
      relax(i, r, c, i + 1);
    }
    for (int c = 0; c < cols; ++c) relax(row + static_cast<std::size_t>(c), r, c, row + static_cast<std::size_t>(c) - 1);
  }
  const auto n = static_cast<std::size_t>(rows * cols);
  nr.resize(n);
  nc.resize(n);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const auto from = static_cast<std::size_t>((r + 1) * stride + c + 1);
      const auto i = static_cast<std::size_t>(r * cols + c);
      const bool none = sr[from] == kNone;
      nr[i] = static_cast<std::int16_t>(none ? -1 : sr[from]);
      nc[i] = static_cast<std::int16_t>(none ? -1 : sc[from]);
    }
  }
}

MeasurementModel::MeasurementModel(const TrackerConfig& config) : config_(config) {
  if (auto error = validate(config)) throw std::invalid_argument(*error);
  const GridGeometry& g = config.grid;
  const auto n = static_cast<std::size_t>(g.cell_count());
  sigma_row_.resize(n);
  sigma_col_.resize(n);
  half_rows_.resize(n);
  half_cols_.resize(n);
  range_m_.resize(n);
  occlusion_margin_m_.resize(n);
  bin_.resize(n);
  bin_lo_.resize(n);
  bin_hi_.resize(n);
  const double bin_rad = config.occlusion_bin_deg * kPi / 180.0;
  bin_count_ = static_cast<int>(std::ceil(2.0 * kPi / bin_rad));
  auto bin_of = [&](double angle) {
    return std::clamp(static_cast<int>((angle + kPi) / bin_rad), 0, bin_count_ - 1);
  };
  for (int row = 0; row < g.rows; ++row) {
    const double z = g.row_centre_z(row);
    const double sigma_z = stereo_sigma_z(std::max(z, 0.0), config.baseline_m, config.focal_px,
                                          config.disparity_sigma_px);  // eq. 15
    for (int col = 0; col < g.cols; ++col) {
      const auto i = static_cast<std::size_t>(row * g.cols + col);
      const double x = g.col_centre_x(col) - config.camera_x_m;
      const double sigma_x = stereo_sigma_x(x, z, sigma_z);  // eq. 16
      sigma_row_[i] = static_cast<float>(sigma_z / g.cell_size_m);  // eq. 17
      sigma_col_[i] = static_cast<float>(sigma_x / g.cell_size_m);
      half_rows_[i] = static_cast<std::int16_t>(
          std::min<long>(g.rows, std::max<long>(config.min_window_half_rows, std::lround(sigma_row_[i]))));
      half_cols_[i] = static_cast<std::int16_t>(
          std::min<long>(g.cols, std::max<long>(config.min_window_half_cols, std::lround(sigma_col_[i]))));
      range_m_[i] = static_cast<float>(std::hypot(x, z));
      occlusion_margin_m_[i] = static_cast<float>(config.occlusion_margin_m + config.occlusion_margin_sigmas * sigma_z);
      // Angular bin of the centre, and the bins the cell covers (from its corners).
      bin_[i] = bin_of(std::atan2(x, z));
      double lo = kPi, hi = -kPi;
      for (int corner = 0; corner < 4; ++corner) {
        const double cx = x + ((corner & 1) ? 0.5 : -0.5) * g.cell_size_m;
        const double cz = z + ((corner & 2) ? 0.5 : -0.5) * g.cell_size_m;
        const double a = std::atan2(cx, cz);
        lo = std::min(lo, a);
        hi = std::max(hi, a);
      }
      const bool straddles_camera = std::abs(x) < 0.5 * g.cell_size_m && std::abs(z) < 0.5 * g.cell_size_m;
      if (hi - lo > kPi || straddles_camera) {  // behind the camera across the branch cut, or at it
        lo = -kPi;
        hi = kPi;
      }
      bin_lo_[i] = bin_of(lo);
      bin_hi_[i] = bin_of(hi);
    }
  }
}

void MeasurementModel::compute(const MeasurementGrid& m, MeasurementWeights& out, const std::uint32_t* cell_start) {
  const GridGeometry& g = config_.grid;
  if (m.geometry.rows != g.rows || m.geometry.cols != g.cols)
    throw std::invalid_argument("measurement grid is " + std::to_string(m.geometry.rows) + "x" +
                                std::to_string(m.geometry.cols) + ", tracker grid is " +
                                std::to_string(g.rows) + "x" + std::to_string(g.cols));
  const auto n = static_cast<std::size_t>(g.cell_count());
  if (m.occupied.size() != n) throw std::invalid_argument("measurement grid: occupied has the wrong size");
  if (!m.in_view.empty() && m.in_view.size() != n)
    throw std::invalid_argument("measurement grid: in_view has the wrong size");
  const int rows = g.rows, cols = g.cols;
  // Back to the defaults: everywhere for a new output, else only where the last call wrote.
  const bool same_output = &out == last_out_ && out.p_occupied.size() == n && out.p_occupied.data() == last_data_;
  if (same_output) {
    for (const std::int32_t cell : needed_) {
      const auto i = static_cast<std::size_t>(cell);
      out.p_occupied[i] = out.p_distance[i] = 0.0f;
      out.w_occupied[i] = out.w_free[i] = 0.5f;
      out.observable[i] = 1;
    }
  } else {
    out.p_occupied.assign(n, 0.0f);
    out.p_distance.assign(n, 0.0f);
    out.w_occupied.assign(n, 0.5f);
    out.w_free.assign(n, 0.5f);
    out.observable.assign(n, 1);
  }
  last_out_ = &out;
  last_data_ = out.p_occupied.data();

  needed_.clear();
  for (std::size_t i = 0; i < n; ++i) {
    if (!cell_start || m.occupied[i] || cell_start[i + 1] > cell_start[i]) needed_.push_back(static_cast<std::int32_t>(i));
  }

  // Eq. 18 in constant time per cell: integral image with a zero first row and column.
  const int stride = cols + 1;
  integral_.assign(static_cast<std::size_t>((rows + 1) * stride), 0);
  for (int r = 0; r < rows; ++r) {
    std::int32_t row_sum = 0;
    const std::uint8_t* occupied = m.occupied.data() + r * cols;
    std::int32_t* line = integral_.data() + (r + 1) * stride + 1;
    const std::int32_t* previous = line - stride;
    for (int c = 0; c < cols; ++c) {
      row_sum += occupied[c] ? 1 : 0;
      line[c] = previous[c] + row_sum;
    }
  }
  for (const std::int32_t cell : needed_) {
    const auto i = static_cast<std::size_t>(cell);
    const int r = cell / cols, c = cell % cols;
    // The window is clipped at the grid border and divided by the cells it really covers.
    const int r0 = std::max(0, r - half_rows_[i]), r1 = std::min(rows - 1, r + half_rows_[i]);
    const int c0 = std::max(0, c - half_cols_[i]), c1 = std::min(cols - 1, c + half_cols_[i]);
    const std::int32_t count = integral_[static_cast<std::size_t>((r1 + 1) * stride + c1 + 1)] -
                               integral_[static_cast<std::size_t>(r0 * stride + c1 + 1)] -
                               integral_[static_cast<std::size_t>((r1 + 1) * stride + c0)] +
                               integral_[static_cast<std::size_t>(r0 * stride + c0)];
    out.p_occupied[i] = static_cast<float>(count) / static_cast<float>((r1 - r0 + 1) * (c1 - c0 + 1));
  }

  if (config_.use_distance_cue) {
    nearest_obstacle_transform(m, nearest_row_, nearest_col_, nearest_scratch_);
    for (const std::int32_t cell : needed_) {
      const auto i = static_cast<std::size_t>(cell);
      if (nearest_row_[i] < 0) continue;
      // Half a cell is the smallest spread a cell-quantised measurement can have.
      const float scale = static_cast<float>(config_.distance_cue_sigma_scale);
      const float sr = std::max(0.5f, scale * sigma_row_[i]), sc = std::max(0.5f, scale * sigma_col_[i]);
      const float dr = static_cast<float>(cell / cols - nearest_row_[i]) / sr;
      const float dc = static_cast<float>(cell % cols - nearest_col_[i]) / sc;
      const float q = dr * dr + dc * dc;
      out.p_distance[i] = q < 40.0f ? std::exp(-0.5f * q) : 0.0f;  // below 2e-9 beyond 6.3 sigma
    }
  }

  const float floor = static_cast<float>(config_.likelihood_floor);
  for (const std::int32_t cell : needed_) {
    const auto i = static_cast<std::size_t>(cell);
    float w_occ = out.p_occupied[i];  // eq. 18
    float w_free = 1.0f - w_occ;      // eq. 19
    if (config_.use_distance_cue) {
      w_occ *= out.p_distance[i];
      w_free *= 1.0f - out.p_distance[i];
    }
    out.w_occupied[i] = std::clamp(w_occ, floor, 1.0f - floor);
    out.w_free[i] = std::clamp(w_free, floor, 1.0f - floor);
  }

  if (!config_.use_visibility) return;
  // Occlusion: in polar order from the camera, cells farther than the first raw obstacle of
  // their bearing (plus a stereo-sized margin) are obstructed. Measured cells were seen.
  first_hit_m_.assign(static_cast<std::size_t>(bin_count_), std::numeric_limits<float>::infinity());
  for (std::size_t i = 0; i < n; ++i) {
    if (!m.occupied[i]) continue;
    for (int b = bin_lo_[i]; b <= bin_hi_[i]; ++b)
      first_hit_m_[static_cast<std::size_t>(b)] = std::min(first_hit_m_[static_cast<std::size_t>(b)], range_m_[i]);
  }
  for (const std::int32_t cell : needed_) {
    const auto i = static_cast<std::size_t>(cell);
    const bool in_view = m.in_view.empty() || m.in_view[i] != 0;
    const bool obstructed = !m.occupied[i] &&
                            range_m_[i] > first_hit_m_[static_cast<std::size_t>(bin_[i])] + occlusion_margin_m_[i];
    if (!in_view || obstructed) {
      out.observable[i] = 0;
      out.w_occupied[i] = 0.5f;
      out.w_free[i] = 0.5f;
    }
  }
}

}  // namespace pgt::grid
