#include "tracker/reconstruction/labelling.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numeric>

#include "tracker/reconstruction/augmented_point.h"
#include "tracker/reconstruction/orientation_histogram.h"

namespace pgt::recon {
namespace {

constexpr float kRadPerDeg = 0.017453292519943295f;

// Running signature of a partial obstacle (section VIII.A: "the cell's contribution to the
// obstacle's overall motion signature is processed and the obstacle's properties are updated").
struct ObstacleMotion {
  float sum_cos = 0.0f, sum_sin = 0.0f;  // point-weighted unit vectors of moving cells
  float sum_speed = 0.0f;
  float moving_weight = 0.0f;
  bool has_static = false;

  void add(const PolarCell& cell) {
    if (cell.motion == CellMotion::kMoving) {
      const auto w = static_cast<float>(cell.moving_points);
      sum_cos += w * std::cos(cell.orientation_deg * kRadPerDeg);
      sum_sin += w * std::sin(cell.orientation_deg * kRadPerDeg);
      sum_speed += w * cell.speed_mps;
      moving_weight += w;
    } else if (cell.motion == CellMotion::kStatic) {
      has_static = true;
    }
  }
  MotionSignature signature() const {
    MotionSignature s;
    if (moving_weight > 0.0f) {
      s.motion = CellMotion::kMoving;
      s.orientation_deg = orientation_deg(sum_cos, sum_sin);
      s.speed_mps = sum_speed / moving_weight;
    } else {
      s.motion = has_static ? CellMotion::kStatic : CellMotion::kUnknown;
    }
    return s;
  }
};

MotionSignature signature_of(const PolarCell& cell) {
  return {cell.motion, cell.orientation_deg, cell.speed_mps};
}

}  // namespace

bool may_join(const MotionSignature& obstacle, const MotionSignature& candidate,
              const ReconstructionConfig& config) {
  if (!config.use_motion) return true;
  const bool obstacle_moves = obstacle.motion == CellMotion::kMoving;
  const bool candidate_moves = candidate.motion == CellMotion::kMoving;
  if (!obstacle_moves && !candidate_moves) return true;  // (a)
  if (obstacle_moves != candidate_moves) {               // (b)
    const CellMotion still = obstacle_moves ? candidate.motion : obstacle.motion;
    return still == CellMotion::kUnknown ? config.join_unknown_with_moving : config.join_static_with_moving;
  }
  // (c)
  const float larger = std::max(obstacle.speed_mps, candidate.speed_mps);
  return angle_difference_deg(obstacle.orientation_deg, candidate.orientation_deg) <
             config.max_orientation_difference_deg &&
         std::fabs(obstacle.speed_mps - candidate.speed_mps) < config.max_speed_difference_fraction * larger;
}

bool are_neighbours(const PolarCell& a, const PolarCell& b, const ReconstructionConfig& config) {
  if (std::abs(a.sector - b.sector) > config.neighbour_reach_cells) return false;
  if (std::abs(a.ring - b.ring) > config.neighbour_reach_cells) return false;
  const float range = std::min(a.mean_range_m, b.mean_range_m);
  const float gap = std::max(config.max_depth_gap_m, config.max_depth_gap_fraction * range);
  return std::fabs(a.mean_range_m - b.mean_range_m) <= gap;
}

Labelling label_cells(const PolarGrid& grid, const ReconstructionConfig& config) {
  const auto n = grid.cells.size();
  Labelling out;
  out.cell_label.assign(n, -1);

  std::vector<int> seeds(n);
  std::iota(seeds.begin(), seeds.end(), 0);
  std::stable_sort(seeds.begin(), seeds.end(), [&](int a, int b) {
    const PolarCell& ca = grid.cells[static_cast<std::size_t>(a)];
    const PolarCell& cb = grid.cells[static_cast<std::size_t>(b)];
    const bool ma = config.use_motion && ca.motion == CellMotion::kMoving;
    const bool mb = config.use_motion && cb.motion == CellMotion::kMoving;
    if (ma != mb) return ma;
    return ca.point_count > cb.point_count;
  });

  const int sectors = grid.geometry.sector_count();
  const int rings = grid.geometry.ring_count();
  const int reach = config.neighbour_reach_cells;
  std::vector<int> queue;
  queue.reserve(n);
  for (const int seed : seeds) {
    if (out.cell_label[static_cast<std::size_t>(seed)] >= 0) continue;
    const int label = out.obstacle_count++;
    ObstacleMotion motion;
    motion.add(grid.cells[static_cast<std::size_t>(seed)]);
    out.cell_label[static_cast<std::size_t>(seed)] = label;
    queue.clear();
    queue.push_back(seed);
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const PolarCell& from = grid.cells[static_cast<std::size_t>(queue[head])];
      for (int s = std::max(0, from.sector - reach); s <= std::min(sectors - 1, from.sector + reach); ++s) {
        for (int r = std::max(0, from.ring - reach); r <= std::min(rings - 1, from.ring + reach); ++r) {
          const int candidate = grid.cell_lookup[static_cast<std::size_t>(s * rings + r)];
          if (candidate < 0 || out.cell_label[static_cast<std::size_t>(candidate)] >= 0) continue;
          const PolarCell& cell = grid.cells[static_cast<std::size_t>(candidate)];
          if (!are_neighbours(from, cell, config)) continue;
          if (!may_join(motion.signature(), signature_of(cell), config)) continue;
          out.cell_label[static_cast<std::size_t>(candidate)] = label;
          motion.add(cell);
          queue.push_back(candidate);
        }
      }
    }
  }
  return out;
}

}  // namespace pgt::recon
