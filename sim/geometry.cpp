#include "sim/geometry.h"

#include <cmath>
#include <limits>

namespace pgt::sim {

const char* to_string(ActorType type) {
  switch (type) {
    case ActorType::kVehicle: return "vehicle";
    case ActorType::kPedestrian: return "pedestrian";
    case ActorType::kParkedVehicle: return "parked_vehicle";
    case ActorType::kStaticObstacle: return "static_obstacle";
  }
  return "unknown";
}

double heading_from_sumo_angle(double angle_deg) {
  const double heading = (90.0 - angle_deg) * M_PI / 180.0;
  return std::atan2(std::sin(heading), std::cos(heading));  // wrap to (-pi, pi]
}

Eigen::Vector2d direction(double heading_rad) { return {std::cos(heading_rad), std::sin(heading_rad)}; }

Eigen::Vector2d box_centre_from_front(const Eigen::Vector2d& front, double heading_rad, double length_m) {
  return front - 0.5 * length_m * direction(heading_rad);
}

Pose2 rig_pose_from_front(const Pose2& front, double baseline_m) {
  const Eigen::Vector2d left(-std::sin(front.heading_rad), std::cos(front.heading_rad));
  const Eigen::Vector2d origin = Eigen::Vector2d(front.x, front.y) + 0.5 * baseline_m * left;
  return {origin.x(), origin.y(), front.heading_rad};
}

double offset_point_speed(double speed_mps, double yaw_rate_rps, double left_offset_m) {
  // Rigid body: v_p = v + w x r with r = left_offset * left; along the heading this is v - w * left_offset.
  return speed_mps - yaw_rate_rps * left_offset_m;
}

EgoTransform::EgoTransform(const Pose2& rig)
    : origin_(rig.x, rig.y),
      forward_(direction(rig.heading_rad)),
      right_(std::sin(rig.heading_rad), -std::cos(rig.heading_rad)) {}

Eigen::Vector2d EgoTransform::point_to_ego(const Eigen::Vector2d& world) const {
  return vector_to_ego(world - origin_);
}

Eigen::Vector2d EgoTransform::vector_to_ego(const Eigen::Vector2d& world) const {
  return {world.dot(right_), world.dot(forward_)};
}

double EgoTransform::heading_to_ego(double heading_world_rad) const {
  const Eigen::Vector2d d = vector_to_ego(direction(heading_world_rad));
  return std::atan2(d.y(), d.x());
}

std::optional<PathGeometry> path_geometry_at(const std::vector<Eigen::Vector2d>& shape,
                                             const Eigen::Vector2d& point, double window_m) {
  if (shape.size() < 2) return std::nullopt;
  // Arc length at each vertex, and the segment nearest to the point.
  std::vector<double> arc(shape.size(), 0.0);
  for (size_t i = 1; i < shape.size(); ++i) arc[i] = arc[i - 1] + (shape[i] - shape[i - 1]).norm();
  size_t best = shape.size();
  double best_d2 = std::numeric_limits<double>::infinity(), best_s = 0;
  for (size_t i = 0; i + 1 < shape.size(); ++i) {
    const Eigen::Vector2d seg = shape[i + 1] - shape[i];
    const double len2 = seg.squaredNorm();
    if (len2 <= 0) continue;
    const double t = std::clamp((point - shape[i]).dot(seg) / len2, 0.0, 1.0);
    const double d2 = (shape[i] + t * seg - point).squaredNorm();
    if (d2 < best_d2) { best_d2 = d2; best = i; best_s = arc[i] + t * std::sqrt(len2); }
  }
  if (best == shape.size()) return std::nullopt;
  const Eigen::Vector2d seg_dir = (shape[best + 1] - shape[best]).normalized();
  PathGeometry straight{std::atan2(seg_dir.y(), seg_dir.x()), 0.0};

  size_t first = shape.size(), last = 0;
  for (size_t i = 0; i < shape.size(); ++i) {
    if (std::abs(arc[i] - best_s) <= window_m) { first = std::min(first, i); last = std::max(last, i); }
  }
  if (first == shape.size() || last < first + 2) return straight;
  const Eigen::Vector2d& a = shape[first];
  const Eigen::Vector2d& b = shape[(first + last) / 2];
  const Eigen::Vector2d& c = shape[last];
  const Eigen::Vector2d ab = b - a, bc = c - b, ca = a - c;
  const double cross = ab.x() * bc.y() - ab.y() * bc.x();
  // Curvature of the circumcircle: 4 * area / (|ab| |bc| |ca|), signed by the turn direction.
  const double curvature = 2.0 * cross / (ab.norm() * bc.norm() * ca.norm());
  if (!std::isfinite(curvature) || std::abs(curvature) < 1e-6) return straight;  // radius > 1000 km
  // Circumcentre, then the tangent at the point's radial direction, oriented with the travel.
  const double d = 2.0 * (a.x() * (b.y() - c.y()) + b.x() * (c.y() - a.y()) + c.x() * (a.y() - b.y()));
  const double a2 = a.squaredNorm(), b2 = b.squaredNorm(), c2 = c.squaredNorm();
  const Eigen::Vector2d centre((a2 * (b.y() - c.y()) + b2 * (c.y() - a.y()) + c2 * (a.y() - b.y())) / d,
                               (a2 * (c.x() - b.x()) + b2 * (a.x() - c.x()) + c2 * (b.x() - a.x())) / d);
  const Eigen::Vector2d radial = point - centre;
  Eigen::Vector2d tangent(-radial.y(), radial.x());  // CCW motion around the centre
  if (curvature < 0) tangent = -tangent;
  if (tangent.dot(seg_dir) < 0) return straight;  // point far off the arc: do not trust the fit
  return PathGeometry{std::atan2(tangent.y(), tangent.x()), curvature};
}

}  // namespace pgt::sim
