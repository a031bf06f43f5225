#include "tracker/reconstruction/envelope.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pgt::recon {
namespace {

constexpr float kDegPerRad = 57.29577951308232f;

float cross(const Eigen::Vector2f& o, const Eigen::Vector2f& a, const Eigen::Vector2f& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// Rectangle with axes u (length) and w = u rotated +90°, from the points' extents.
OrientedRectangle rectangle_along(const std::vector<Eigen::Vector2f>& pts, const Eigen::Vector2f& u) {
  const Eigen::Vector2f w(-u.y(), u.x());
  float u_min = std::numeric_limits<float>::max(), u_max = -u_min;
  float w_min = u_min, w_max = -u_min;
  for (const Eigen::Vector2f& p : pts) {
    const float pu = p.dot(u), pw = p.dot(w);
    u_min = std::min(u_min, pu);
    u_max = std::max(u_max, pu);
    w_min = std::min(w_min, pw);
    w_max = std::max(w_max, pw);
  }
  OrientedRectangle r;
  r.orientation_deg = std::atan2(u.y(), u.x()) * kDegPerRad;
  if (r.orientation_deg < 0.0f) r.orientation_deg += 360.0f;
  r.length_m = u_max - u_min;
  r.width_m = w_max - w_min;
  r.centre_xz = 0.5f * (u_min + u_max) * u + 0.5f * (w_min + w_max) * w;
  r.corners_xz = {u_min * u + w_min * w, u_max * u + w_min * w, u_max * u + w_max * w, u_min * u + w_max * w};
  return r;
}

}  // namespace

std::vector<Eigen::Vector2f> convex_hull(std::vector<Eigen::Vector2f> p) {
  std::sort(p.begin(), p.end(), [](const Eigen::Vector2f& a, const Eigen::Vector2f& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return p;
  std::vector<Eigen::Vector2f> hull(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {  // lower chain
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p[i]) <= 0.0f) --k;
    hull[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i-- > 0;) {  // upper chain
    while (k >= t && cross(hull[k - 2], hull[k - 1], p[i]) <= 0.0f) --k;
    hull[k++] = p[i];
  }
  hull.resize(k - 1);
  return hull;
}

OrientedRectangle enclosing_rectangle(const std::vector<Eigen::Vector2f>& points_xz, float orientation_deg) {
  const float a = orientation_deg / kDegPerRad;
  OrientedRectangle r = rectangle_along(points_xz, Eigen::Vector2f(std::cos(a), std::sin(a)));
  r.orientation_deg = orientation_deg;  // keep the caller's angle exactly (no re-wrapping)
  return r;
}

OrientedRectangle minimum_area_rectangle(const std::vector<Eigen::Vector2f>& hull) {
  if (hull.empty()) return {};
  if (hull.size() == 1) {
    OrientedRectangle r;
    r.centre_xz = hull[0];
    r.corners_xz = {hull[0], hull[0], hull[0], hull[0]};
    return r;
  }
  OrientedRectangle best;
  float best_area = std::numeric_limits<float>::max();
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2f edge = hull[(i + 1) % hull.size()] - hull[i];
    const float len = edge.norm();
    if (len <= 0.0f) continue;
    const OrientedRectangle r = rectangle_along(hull, edge / len);
    const float area = r.length_m * r.width_m;
    // Ties (a segment: zero area for its own direction) prefer the longer length axis.
    if (area < best_area - 1e-9f || (area <= best_area + 1e-9f && r.length_m > best.length_m)) {
      best_area = area;
      best = r;
    }
  }
  // Length axis = the longer side; then fold the direction into [0, 180).
  if (best.width_m > best.length_m) {
    const float a = (best.orientation_deg + 90.0f) / kDegPerRad;
    best = rectangle_along(hull, Eigen::Vector2f(std::cos(a), std::sin(a)));
  }
  if (best.orientation_deg >= 180.0f) {
    const float a = (best.orientation_deg - 180.0f) / kDegPerRad;
    best = rectangle_along(hull, Eigen::Vector2f(std::cos(a), std::sin(a)));
  }
  if (best.orientation_deg >= 180.0f) best.orientation_deg -= 180.0f;  // float round-off at 180
  return best;
}

}  // namespace pgt::recon
