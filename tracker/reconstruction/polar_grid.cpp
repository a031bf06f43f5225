#include "tracker/reconstruction/polar_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "tracker/reconstruction/orientation_histogram.h"

namespace pgt::recon {
namespace {
constexpr float kDegPerRad = 57.29577951308232f;
constexpr float kRadPerDeg = 1.0f / kDegPerRad;
}  // namespace

PolarGridGeometry PolarGridGeometry::from_config(const ReconstructionConfig& c) {
  PolarGridGeometry g;
  g.angle_step_deg = c.polar_angle_step_deg;
  g.half_fov_deg = c.polar_half_fov_deg;
  g.min_range_m = c.polar_min_range_m;
  g.max_range_m = c.polar_max_range_m;
  g.range_cell_fraction = c.polar_range_cell_fraction;
  return g;
}

int PolarGridGeometry::sector_count() const {
  return static_cast<int>(std::ceil(2.0f * half_fov_deg / angle_step_deg));
}

int PolarGridGeometry::ring_count() const {
  return static_cast<int>(std::ceil(std::log(max_range_m / min_range_m) / std::log1p(range_cell_fraction)));
}

float PolarGridGeometry::ring_inner_range_m(int ring) const {
  // Geometric rings: depth = fraction * range, so the cell's footprint scales with range.
  return min_range_m * std::pow(1.0f + range_cell_fraction, static_cast<float>(ring));
}

std::optional<int> PolarGridGeometry::cell_of(float x_m, float z_m) const {
  const float range = std::sqrt(x_m * x_m + z_m * z_m);
  if (!(range >= min_range_m && range < max_range_m)) return std::nullopt;
  const float azimuth_deg = std::atan2(x_m, z_m) * kDegPerRad;
  if (!(azimuth_deg >= -half_fov_deg && azimuth_deg < half_fov_deg)) return std::nullopt;
  const int sectors = sector_count();
  const int rings = ring_count();
  const int sector = std::min(sectors - 1, static_cast<int>((azimuth_deg + half_fov_deg) / angle_step_deg));
  const int ring =
      std::min(rings - 1, static_cast<int>(std::log(range / min_range_m) / std::log1p(range_cell_fraction)));
  return sector * rings + ring;
}

std::array<Eigen::Vector2f, 4> PolarGridGeometry::cell_corners_xz(int cell) const {
  const int rings = ring_count();
  const int sector = cell / rings;
  const int ring = cell % rings;
  const float a0 = (-half_fov_deg + static_cast<float>(sector) * angle_step_deg) * kRadPerDeg;
  const float a1 = a0 + angle_step_deg * kRadPerDeg;
  const float r0 = ring_inner_range_m(ring);
  const float r1 = r0 * (1.0f + range_cell_fraction);
  const auto at = [](float r, float a) { return Eigen::Vector2f(r * std::sin(a), r * std::cos(a)); };
  return {at(r0, a0), at(r0, a1), at(r1, a1), at(r1, a0)};
}

PolarBinner::PolarBinner(const PolarGridGeometry& g)
    : sectors_(g.sector_count()),
      rings_(g.ring_count()),
      min_range_m_(g.min_range_m),
      max_range_m_(g.max_range_m),
      log_min_range_(std::log(g.min_range_m)),
      inv_log_ratio_(1.0f / std::log1p(g.range_cell_fraction)) {
  tan_edges_.resize(static_cast<std::size_t>(sectors_) + 1);
  for (int s = 0; s <= sectors_; ++s)
    tan_edges_[static_cast<std::size_t>(s)] =
        std::tan((-g.half_fov_deg + static_cast<float>(s) * g.angle_step_deg) * kRadPerDeg);
  tan_edges_[0] = std::tan(-g.half_fov_deg * kRadPerDeg);
  tan_edges_.back() = std::tan(g.half_fov_deg * kRadPerDeg);  // the field of view ends here
  // Table step below half the narrowest sector (in tan, the one at 0°): each step holds at
  // most one sector edge, so one comparison corrects the table's answer.
  float narrowest = std::numeric_limits<float>::max();
  for (int s = 0; s < sectors_; ++s)
    narrowest = std::min(narrowest, tan_edges_[static_cast<std::size_t>(s) + 1] - tan_edges_[static_cast<std::size_t>(s)]);
  const float step = 0.5f * narrowest;
  tan_min_ = tan_edges_[0];
  inv_tan_step_ = 1.0f / step;
  const auto steps = static_cast<std::size_t>(std::ceil((tan_edges_.back() - tan_min_) * inv_tan_step_)) + 1;
  sector_table_.resize(steps);
  int s = 0;
  for (std::size_t i = 0; i < steps; ++i) {
    const float t = tan_min_ + static_cast<float>(i) * step;
    while (s + 1 < sectors_ && tan_edges_[static_cast<std::size_t>(s) + 1] <= t) ++s;
    sector_table_[i] = s;
  }
}

int PolarBinner::cell_of(float x_m, float z_m, float& range_m) const {
  range_m = std::sqrt(x_m * x_m + z_m * z_m);
  if (!(range_m >= min_range_m_ && range_m < max_range_m_) || !(z_m > 0.0f)) return -1;
  const float t = x_m / z_m;  // tan(azimuth), monotonic over the field of view (< 90°)
  if (!(t >= tan_edges_.front() && t < tan_edges_.back())) return -1;
  const auto i = std::min(sector_table_.size() - 1, static_cast<std::size_t>((t - tan_min_) * inv_tan_step_));
  int sector = sector_table_[i];
  if (sector + 1 < sectors_ && t >= tan_edges_[static_cast<std::size_t>(sector) + 1]) ++sector;
  const int ring = std::min(rings_ - 1, static_cast<int>((std::log(range_m) - log_min_range_) * inv_log_ratio_));
  return sector * rings_ + std::max(0, ring);
}

PolarGrid build_polar_grid(const std::vector<AugmentedPoint>& points, const ReconstructionConfig& config) {
  PolarGrid grid;
  grid.geometry = PolarGridGeometry::from_config(config);
  const int cell_count = grid.geometry.cell_count();

  // Counting sort of the points by cell: contiguous per-cell point lists in O(N + cells).
  const PolarBinner binner(grid.geometry);
  std::vector<int> point_cell(points.size(), -1);
  std::vector<float> point_range(points.size(), 0.0f);
  std::vector<int> count(static_cast<std::size_t>(cell_count) + 1, 0);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const int c = binner.cell_of(points[i].position.x(), points[i].position.z(), point_range[i]);
    point_cell[i] = c;
    if (c >= 0) ++count[static_cast<std::size_t>(c) + 1];
  }
  for (int c = 0; c < cell_count; ++c) count[static_cast<std::size_t>(c) + 1] += count[static_cast<std::size_t>(c)];
  const int binned = count[static_cast<std::size_t>(cell_count)];
  grid.point_order.assign(static_cast<std::size_t>(binned), 0);
  std::vector<int> cursor(count.begin(), count.end() - 1);
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (point_cell[i] >= 0) grid.point_order[static_cast<std::size_t>(cursor[static_cast<std::size_t>(point_cell[i])]++)] = static_cast<int>(i);
  }

  grid.cell_lookup.assign(static_cast<std::size_t>(cell_count), -1);
  const int rings = grid.geometry.ring_count();
  OrientationHistogram histogram(config.histogram_bin_deg);
  for (int c = 0; c < cell_count; ++c) {
    const int begin = count[static_cast<std::size_t>(c)];
    const int n = count[static_cast<std::size_t>(c) + 1] - begin;
    if (n < config.min_points_per_cell) continue;
    PolarCell cell;
    cell.cell = c;
    cell.sector = c / rings;
    cell.ring = c % rings;
    cell.first_point = begin;
    cell.point_count = n;
    histogram.clear();
    float range_sum = 0.0f;
    for (int k = begin; k < begin + n; ++k) {
      const auto index = static_cast<std::size_t>(grid.point_order[static_cast<std::size_t>(k)]);
      const AugmentedPoint& p = points[index];
      range_sum += point_range[index];
      if (p.motion == MotionState::kMoving) {
        ++cell.moving_points;
        histogram.add(p.orientation_deg, p.speed_mps);  // Fig. 6c: one vote per point
      } else if (p.motion == MotionState::kStatic) {
        ++cell.static_points;
      }
    }
    cell.mean_range_m = range_sum / static_cast<float>(n);
    if (cell.moving_points > 0 &&
        static_cast<float>(cell.moving_points) >= config.cell_moving_fraction * static_cast<float>(n)) {
      const HistogramPeak peak = histogram.largest_peak();  // the cell's dominant direction
      cell.motion = CellMotion::kMoving;
      cell.orientation_deg = peak.orientation_deg;
      cell.speed_mps = peak.mean_speed_mps;
    } else if (cell.static_points > 0 && cell.static_points >= n - cell.moving_points - cell.static_points) {
      // Not moving, and at least as many measured-static points as points without information.
      cell.motion = CellMotion::kStatic;
    } else {
      cell.motion = CellMotion::kUnknown;
    }
    grid.cell_lookup[static_cast<std::size_t>(c)] = static_cast<int>(grid.cells.size());
    grid.cells.push_back(cell);
  }
  return grid;
}

}  // namespace pgt::recon
