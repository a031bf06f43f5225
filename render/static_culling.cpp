#include "render/static_culling.h"

#include <algorithm>
#include <array>

namespace pgt::render::mesh {

std::vector<StaticBlock> make_static_blocks(const std::vector<Vertex>& vertices, int triangles_per_block) {
  std::vector<StaticBlock> blocks;
  const int per_block = 3 * std::max(1, triangles_per_block);
  const int n = static_cast<int>(vertices.size());
  for (int first = 0; first < n; first += per_block) {
    StaticBlock b;
    b.first = first;
    b.count = std::min(per_block, n - first);
    for (int i = first; i < first + b.count; ++i) {
      const auto& p = vertices[static_cast<std::size_t>(i)].position;
      b.box.extend(Eigen::Vector3d(p[0], p[1], p[2]));
    }
    blocks.push_back(b);
  }
  return blocks;
}

std::vector<std::pair<int, int>> visible_runs(const std::vector<StaticBlock>& blocks,
                                              const Eigen::Matrix4d& clip_from_scene) {
  // The six clip planes (w + x, w - x, w + y, w - y, z, w - z >= 0 inside) as rows on scene points.
  const Eigen::Matrix4d& m = clip_from_scene;
  const std::array<Eigen::RowVector4d, 6> planes = {m.row(3) + m.row(0), m.row(3) - m.row(0), m.row(3) + m.row(1),
                                                    m.row(3) - m.row(1), m.row(2),             m.row(3) - m.row(2)};
  std::vector<std::pair<int, int>> runs;
  for (const StaticBlock& b : blocks) {
    bool outside = false;
    for (const Eigen::RowVector4d& plane : planes) {
      bool all_out = true;
      for (int corner = 0; corner < 8 && all_out; ++corner) {
        const Eigen::Vector4d p((corner & 1) ? b.box.max().x() : b.box.min().x(),
                                (corner & 2) ? b.box.max().y() : b.box.min().y(),
                                (corner & 4) ? b.box.max().z() : b.box.min().z(), 1.0);
        // Outside by more than float rounding of the terms could undo (GL clips in float).
        const double magnitude = plane.cwiseAbs().dot(p.cwiseAbs());
        all_out = plane.dot(p) < -(1e-5 * magnitude + 1e-9);
      }
      if (all_out) {
        outside = true;
        break;
      }
    }
    if (outside) continue;
    if (!runs.empty() && runs.back().first + runs.back().second == b.first) runs.back().second += b.count;
    else runs.emplace_back(b.first, b.count);
  }
  return runs;
}

}  // namespace pgt::render::mesh
