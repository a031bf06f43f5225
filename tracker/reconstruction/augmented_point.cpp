#include "tracker/reconstruction/augmented_point.h"

#include <cmath>

namespace pgt::recon {

float orientation_deg(float vx_mps, float vz_mps) {
  constexpr float kDegPerRad = 57.29577951308232f;
  float deg = std::atan2(vz_mps, vx_mps) * kDegPerRad;
  if (deg < 0.0f) deg += 360.0f;
  return deg >= 360.0f ? 0.0f : deg;  // -0 rounding can give exactly 360
}

std::vector<AugmentedPoint> augment_points(const std::vector<Eigen::Vector3f>& points_ego,
                                           const grid::CellEstimates& cells,
                                           const ReconstructionConfig& config) {
  const grid::GridGeometry& g = cells.geometry;
  const auto cell_count = static_cast<std::size_t>(g.cell_count());
  // A CellEstimates that was never resized gives no motion, not a fault.
  const bool has_cells = cells.vx.size() == cell_count && cells.vz.size() == cell_count &&
                         cells.has_velocity.size() == cell_count &&
                         (!config.require_dynamic_flag || cells.dynamic.size() == cell_count);
  const float static_speed_sq = config.static_speed_mps * config.static_speed_mps;

  const auto in_height = [&config](const Eigen::Vector3f& p) {
    return p.y() >= config.min_height_m && p.y() <= config.max_height_m;  // false for NaN too
  };
  // Most stereo points are road points: count first so the output is allocated once, at its
  // size, not at the size of the input.
  std::size_t kept = 0;
  for (const Eigen::Vector3f& p : points_ego) kept += in_height(p) ? 1 : 0;
  std::vector<AugmentedPoint> out;
  out.reserve(kept);
  for (std::size_t i = 0; i < points_ego.size(); ++i) {
    const Eigen::Vector3f& p = points_ego[i];
    if (!in_height(p)) continue;
    AugmentedPoint a;
    a.position = p;
    a.source_index = static_cast<int>(i);
    if (has_cells) {
      if (const auto cell = g.cell_of(p.x(), p.z())) {
        const auto c = static_cast<std::size_t>(*cell);
        if (cells.has_velocity[c] != 0) {
          const float vx = cells.vx[c];
          const float vz = cells.vz[c];
          const float speed_sq = vx * vx + vz * vz;
          a.speed_mps = std::sqrt(speed_sq);
          const bool dynamic_ok = !config.require_dynamic_flag || cells.dynamic[c] != 0;
          if (speed_sq >= static_speed_sq && dynamic_ok) {
            a.motion = MotionState::kMoving;
            a.orientation_deg = orientation_deg(vx, vz);
          } else {
            a.motion = MotionState::kStatic;
          }
        }
      }
    }
    out.push_back(a);
  }
  return out;
}

}  // namespace pgt::recon
