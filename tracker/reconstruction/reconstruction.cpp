#include "tracker/reconstruction/reconstruction.h"

#include <algorithm>
#include <limits>

#include "tracker/reconstruction/envelope.h"
#include "tracker/reconstruction/labelling.h"

namespace pgt::recon {
namespace {

struct Group {
  std::vector<int> cells;  // indices into PolarGrid::cells
  int point_count = 0;
  int sector_min = std::numeric_limits<int>::max(), sector_max = -1;
  int ring_min = std::numeric_limits<int>::max(), ring_max = -1;
};

Cuboid build_cuboid(const Group& group, const std::vector<AugmentedPoint>& points, const PolarGrid& grid,
                    const ReconstructionConfig& config) {
  Cuboid c;
  c.point_count = group.point_count;
  c.cell_count = static_cast<int>(group.cells.size());

  // Unoriented 3-D bounds and bird's-eye points of the obstacle's own cells.
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max());
  Eigen::Vector3f hi = -lo;
  std::vector<Eigen::Vector2f> xz;
  xz.reserve(static_cast<std::size_t>(group.point_count));
  for (const int ci : group.cells) {
    const PolarCell& cell = grid.cells[static_cast<std::size_t>(ci)];
    for (int k = cell.first_point; k < cell.first_point + cell.point_count; ++k) {
      const Eigen::Vector3f& p = points[static_cast<std::size_t>(grid.point_order[static_cast<std::size_t>(k)])].position;
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
      xz.emplace_back(p.x(), p.z());
    }
  }
  c.bounds_min = lo;
  c.bounds_max = hi;
  c.bottom_y = lo.y();
  c.top_y = hi.y();

  // Section VIII.B: every motion vector within the bounds votes in the obstacle's histogram.
  // The bounds lie within the polar cells spanned by the group's cells, so only those are read.
  OrientationHistogram histogram(config.histogram_bin_deg);
  int in_bounds = 0;
  const int rings = grid.geometry.ring_count();
  for (int s = group.sector_min; s <= group.sector_max; ++s) {
    for (int r = group.ring_min; r <= group.ring_max; ++r) {
      const int ci = grid.cell_lookup[static_cast<std::size_t>(s * rings + r)];
      if (ci < 0) continue;
      const PolarCell& cell = grid.cells[static_cast<std::size_t>(ci)];
      for (int k = cell.first_point; k < cell.first_point + cell.point_count; ++k) {
        const AugmentedPoint& p = points[static_cast<std::size_t>(grid.point_order[static_cast<std::size_t>(k)])];
        if ((p.position.array() < lo.array()).any() || (p.position.array() > hi.array()).any()) continue;
        ++in_bounds;
        if (p.has_motion()) histogram.add(p.orientation_deg, p.speed_mps);
      }
    }
  }
  const MotionOrientation motion = motion_orientation(histogram, in_bounds, config);
  c.points_in_bounds = in_bounds;
  c.motion_votes = motion.votes;
  c.motion_peak_weight = motion.peak.weight;
  c.motion_peaks = motion.peaks;
  c.motion_orientation_valid = motion.valid;
  c.motion_orientation_deg = motion.valid ? motion.peak.orientation_deg : 0.0f;

  // The envelope is always computed, so the two estimates can be compared (Fig. 16).
  const OrientedRectangle envelope = visible_sides_rectangle(xz);
  c.geometry_orientation_deg = envelope.orientation_deg;

  OrientedRectangle box = envelope;
  if (motion.valid) {
    box = enclosing_rectangle(xz, motion.peak.orientation_deg);
    c.source = OrientationSource::kMotion;
    c.orientation_deg = motion.peak.orientation_deg;
    c.speed_mps = motion.peak.mean_speed_mps;
    c.has_motion = true;
  } else {
    c.source = OrientationSource::kGeometry;
    c.orientation_deg = envelope.orientation_deg;
  }
  c.centre_xz = box.centre_xz;
  c.length_m = box.length_m;
  c.width_m = box.width_m;
  c.corners_xz = box.corners_xz;
  return c;
}

}  // namespace

MotionOrientation motion_orientation(const OrientationHistogram& histogram, int points_in_bounds,
                                     const ReconstructionConfig& config) {
  MotionOrientation m;
  m.votes = histogram.total_weight();
  m.points_in_bounds = points_in_bounds;
  if (m.votes <= 0.0f) return m;  // static or unknown obstacle: no motion orientation
  m.peaks = histogram.peaks();
  m.peak = m.peaks.front();
  m.valid = m.peak.weight >= static_cast<float>(config.min_motion_peak_points) &&
            m.peak.weight >= config.min_motion_peak_fraction * m.votes &&
            m.votes >= config.min_moving_point_fraction * static_cast<float>(points_in_bounds) &&
            m.peak.mean_speed_mps >= config.static_speed_mps;
  return m;
}

ReconstructionResult reconstruct(const std::vector<AugmentedPoint>& points, const ReconstructionConfig& config) {
  ReconstructionResult result;
  // Stage 1: the polar grid, with each cell's points and dominant motion.
  result.polar_grid = build_polar_grid(points, config);
  const PolarGrid& grid = result.polar_grid;
  // Stage 2: labelling by vicinity and motion.
  const Labelling labelling = label_cells(grid, config);

  std::vector<Group> groups(static_cast<std::size_t>(labelling.obstacle_count));
  for (std::size_t ci = 0; ci < grid.cells.size(); ++ci) {
    const PolarCell& cell = grid.cells[ci];
    Group& g = groups[static_cast<std::size_t>(labelling.cell_label[ci])];
    g.cells.push_back(static_cast<int>(ci));
    g.point_count += cell.point_count;
    g.sector_min = std::min(g.sector_min, cell.sector);
    g.sector_max = std::max(g.sector_max, cell.sector);
    g.ring_min = std::min(g.ring_min, cell.ring);
    g.ring_max = std::max(g.ring_max, cell.ring);
  }

  // Obstacles: groups large enough, each fitted with an oriented cuboid.
  result.cell_object.assign(grid.cells.size(), -1);
  result.point_object.assign(points.size(), -1);
  for (const Group& g : groups) {
    if (g.point_count < config.min_object_points) continue;
    const int id = static_cast<int>(result.objects.size());
    result.objects.push_back(build_cuboid(g, points, grid, config));
    for (const int ci : g.cells) {
      result.cell_object[static_cast<std::size_t>(ci)] = id;
      const PolarCell& cell = grid.cells[static_cast<std::size_t>(ci)];
      for (int k = cell.first_point; k < cell.first_point + cell.point_count; ++k)
        result.point_object[static_cast<std::size_t>(grid.point_order[static_cast<std::size_t>(k)])] = id;
    }
  }
  return result;
}

}  // namespace pgt::recon
