#include "tracker/reconstruction/envelope.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pgt::recon {
namespace {

constexpr float kDegPerRad = 57.29577951308232f;

// The points' extents along u and along w = u rotated +90°.
struct Extents {
  float u_min = std::numeric_limits<float>::max(), u_max = -std::numeric_limits<float>::max();
  float w_min = std::numeric_limits<float>::max(), w_max = -std::numeric_limits<float>::max();
};
Extents extents_along(const std::vector<Eigen::Vector2f>& pts, const Eigen::Vector2f& u, const Eigen::Vector2f& w) {
  Extents e;
  for (const Eigen::Vector2f& p : pts) {
    const float pu = p.dot(u), pw = p.dot(w);
    e.u_min = std::min(e.u_min, pu);
    e.u_max = std::max(e.u_max, pu);
    e.w_min = std::min(e.w_min, pw);
    e.w_max = std::max(e.w_max, pw);
  }
  return e;
}

// Rectangle with axes u (length) and w = u rotated +90°, from the points' extents.
OrientedRectangle rectangle_along(const std::vector<Eigen::Vector2f>& pts, const Eigen::Vector2f& u) {
  const Eigen::Vector2f w(-u.y(), u.x());
  const auto [u_min, u_max, w_min, w_max] = extents_along(pts, u, w);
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

OrientedRectangle enclosing_rectangle(const std::vector<Eigen::Vector2f>& points_xz, float orientation_deg) {
  const float a = orientation_deg / kDegPerRad;
  OrientedRectangle r = rectangle_along(points_xz, Eigen::Vector2f(std::cos(a), std::sin(a)));
  r.orientation_deg = orientation_deg;  // keep the caller's angle exactly (no re-wrapping)
  return r;
}

OrientedRectangle visible_sides_rectangle(const std::vector<Eigen::Vector2f>& points_xz, float coarse_step_deg,
                                          float fine_step_deg, int max_points) {
  if (points_xz.empty()) return {};
  // An even subsample bounds the cost: the faces are dense, a few hundred points trace them.
  std::vector<Eigen::Vector2f> pts;
  const std::size_t stride = std::max<std::size_t>(1, points_xz.size() / static_cast<std::size_t>(std::max(1, max_points)));
  pts.reserve(points_xz.size() / stride + 1);
  for (std::size_t i = 0; i < points_xz.size(); i += stride) pts.push_back(points_xz[i]);

  // Closeness to the envelope's sides for axis angle theta (degrees, period 90°).
  const auto cost = [&pts](float theta_deg) {
    const float a = theta_deg / kDegPerRad;
    const Eigen::Vector2f u(std::cos(a), std::sin(a));
    const Eigen::Vector2f w(-u.y(), u.x());
    const auto [u_min, u_max, w_min, w_max] = extents_along(pts, u, w);
    float sum = 0.0f;
    for (const Eigen::Vector2f& p : pts) {
      const float pu = p.dot(u), pw = p.dot(w);
      sum += std::min(std::min(u_max - pu, pu - u_min), std::min(w_max - pw, pw - w_min));
    }
    return sum;
  };
  float best = 0.0f;
  float best_cost = std::numeric_limits<float>::max();
  for (float t = 0.0f; t < 90.0f; t += coarse_step_deg) {
    const float c = cost(t);
    if (c < best_cost) best_cost = c, best = t;
  }
  const float centre = best;
  for (float t = centre - coarse_step_deg; t <= centre + coarse_step_deg; t += fine_step_deg) {
    const float c = cost(t);
    if (c < best_cost) best_cost = c, best = t;
  }
  const float a = best / kDegPerRad;
  OrientedRectangle r = rectangle_along(points_xz, Eigen::Vector2f(std::cos(a), std::sin(a)));
  // Length axis = the longer side; then fold the direction into [0, 180).
  float orientation = r.width_m > r.length_m ? r.orientation_deg + 90.0f : r.orientation_deg;
  orientation = std::fmod(orientation, 180.0f);
  if (orientation < 0.0f) orientation += 180.0f;
  r = enclosing_rectangle(points_xz, orientation);
  return r;
}

}  // namespace pgt::recon
