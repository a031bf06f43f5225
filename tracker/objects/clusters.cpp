#include "tracker/objects/clusters.h"

namespace pgt::objects {

std::vector<Cluster> clusters_from_reconstruction(const std::vector<recon::AugmentedPoint>& points,
                                                  const recon::ReconstructionResult& result, double cell_m) {
  std::vector<std::vector<Eigen::Vector2d>> xz(result.objects.size());
  std::vector<std::vector<double>> heights(result.objects.size());
  for (std::size_t i = 0; i < points.size() && i < result.point_object.size(); ++i) {
    const int k = result.point_object[i];
    if (k < 0 || static_cast<std::size_t>(k) >= xz.size()) continue;
    const Eigen::Vector3f& p = points[i].position;
    xz[static_cast<std::size_t>(k)].emplace_back(p.x(), p.z());
    heights[static_cast<std::size_t>(k)].push_back(p.y());
  }
  std::vector<Cluster> out;
  out.reserve(xz.size());
  for (std::size_t k = 0; k < xz.size(); ++k) out.push_back(bin_points(xz[k], cell_m, heights[k]));
  return out;
}

}  // namespace pgt::objects
