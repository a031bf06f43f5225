#include "tracker/objects/box_fit.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <utility>

namespace pgt::objects {
namespace {

constexpr double kPi = 3.14159265358979323846;
// An axis within 20 deg of the ray is seen head-on at its end that faces the camera: a face whose
// pixels share one disparity (the face noise below).
constexpr double kHeadOnCos = 0.94;  // cos 20 deg
double radians(double deg) { return deg * kPi / 180.0; }

// Zhang et al.'s closeness score of the rectangle at angle theta: each axis keeps the edge its
// cells lie nearer to as a whole (the two sides of the visible L), each cell scores 1 / its
// distance to the nearer of those two edges (at least d0).
double closeness(const Cluster& cluster, double theta, double d0, std::vector<Eigen::Vector2d>& projections) {
  const Eigen::Vector2d a1 = axis(theta, 0), a2 = axis(theta, 1);
  projections.resize(cluster.size());
  double min1 = INFINITY, max1 = -INFINITY, min2 = INFINITY, max2 = -INFINITY;
  for (std::size_t k = 0; k < cluster.size(); ++k) {
    const double p1 = cluster[k].xz.dot(a1), p2 = cluster[k].xz.dot(a2);
    projections[k] = {p1, p2};
    min1 = std::min(min1, p1), max1 = std::max(max1, p1), min2 = std::min(min2, p2), max2 = std::max(max2, p2);
  }
  double to_max1 = 0, to_min1 = 0, to_max2 = 0, to_min2 = 0;  // squared norms of the distance vectors
  for (const Eigen::Vector2d& p : projections) {
    to_max1 += (max1 - p.x()) * (max1 - p.x()), to_min1 += (p.x() - min1) * (p.x() - min1);
    to_max2 += (max2 - p.y()) * (max2 - p.y()), to_min2 += (p.y() - min2) * (p.y() - min2);
  }
  const bool use_max1 = to_max1 < to_min1, use_max2 = to_max2 < to_min2;
  double score = 0;
  for (const Eigen::Vector2d& p : projections) {
    const double d1 = use_max1 ? max1 - p.x() : p.x() - min1, d2 = use_max2 ? max2 - p.y() : p.y() - min2;
    score += 1.0 / std::max(std::min(d1, d2), d0);
  }
  return score;
}

// The outermost values at either end that are supported: `support` more values follow within
// 1.5 spacing each (a stray cell beyond the object's surface is skipped, at most a tenth of them).
std::pair<double, double> supported_ends(std::vector<double>& v, int support, double spacing) {
  std::sort(v.begin(), v.end());
  const auto n = static_cast<std::ptrdiff_t>(v.size());
  const std::ptrdiff_t k = std::min<std::ptrdiff_t>(support, n - 1), skip_max = n / 10;
  const double reach = 1.5 * spacing * static_cast<double>(k);
  std::ptrdiff_t lo = 0, hi = n - 1;
  while (lo < skip_max && v[static_cast<std::size_t>(lo + k)] - v[static_cast<std::size_t>(lo)] > reach) ++lo;
  while (n - 1 - hi < skip_max && v[static_cast<std::size_t>(hi)] - v[static_cast<std::size_t>(hi - k)] > reach) --hi;
  return {v[static_cast<std::size_t>(lo)], v[static_cast<std::size_t>(hi)]};
}

}  // namespace

Eigen::Vector2d axis(double angle_rad, int i) {
  const double c = std::cos(angle_rad), s = std::sin(angle_rad);
  return i == 0 ? Eigen::Vector2d(c, s) : Eigen::Vector2d(-s, c);
}

Eigen::Vector2d Box::centre() const {
  return 0.5 * (lo[0] + hi[0]) * axis(angle_rad, 0) + 0.5 * (lo[1] + hi[1]) * axis(angle_rad, 1);
}

Cluster bin_points(const std::vector<Eigen::Vector2d>& points_xz, double cell_m, const std::vector<double>& heights_m) {
  std::map<std::pair<std::int64_t, std::int64_t>, CellPoint> cells;  // ordered: the same cluster every run
  const bool heights = heights_m.size() == points_xz.size();
  for (std::size_t i = 0; i < points_xz.size(); ++i) {
    const Eigen::Vector2d& p = points_xz[i];
    const auto key = std::make_pair(static_cast<std::int64_t>(std::floor(p.x() / cell_m)),
                                    static_cast<std::int64_t>(std::floor(p.y() / cell_m)));
    CellPoint& c = cells[key];
    if (heights) c.top_m = c.points == 0 ? heights_m[i] : std::max(c.top_m, heights_m[i]);
    c.xz += p;
    ++c.points;
  }
  Cluster out;
  out.reserve(cells.size());
  for (auto& [key, c] : cells) {
    c.xz /= static_cast<double>(c.points);
    out.push_back(c);
  }
  return out;
}

double highest_m(const Cluster& cluster) {
  double top = -std::numeric_limits<double>::infinity();
  for (const CellPoint& c : cluster) top = std::max(top, c.top_m);
  return top;
}

double l_shape_angle(const Cluster& cluster, double step_deg, double min_distance_m) {
  if (cluster.size() < 2) return 0.0;
  std::vector<Eigen::Vector2d> projections;
  auto best_in = [&](double from, double to, double step) {
    double best = from, best_score = -1;
    for (double theta = from; theta < to; theta += step) {
      const double score = closeness(cluster, theta, min_distance_m, projections);
      if (score > best_score) best = theta, best_score = score;
    }
    return best;
  };
  const double step = radians(step_deg);
  const double coarse = best_in(0.0, kPi / 2, step);
  // Refine within one coarse step either side, at a fifth of it.
  double fine = best_in(coarse - step, coarse + step, step / 5);
  fine = std::fmod(fine, kPi / 2);
  return fine < 0 ? fine + kPi / 2 : fine;
}

Box box_at(const Cluster& cluster, double angle_rad, int end_support_cells, double cell_m) {
  Box box;
  box.angle_rad = angle_rad;
  if (cluster.empty()) return box;
  for (int i = 0; i < 2; ++i) {
    const Eigen::Vector2d a = axis(angle_rad, i);
    std::vector<double> p;
    p.reserve(cluster.size());
    for (const CellPoint& c : cluster) p.push_back(c.xz.dot(a));
    std::tie(box.lo[static_cast<std::size_t>(i)], box.hi[static_cast<std::size_t>(i)]) =
        supported_ends(p, end_support_cells, cell_m);
  }
  return box;
}

Box with_face_ends(const Cluster& cluster, const Box& box, int rank_points, double min_width_m, double max_angle_deg) {
  if (rank_points <= 0 || cluster.empty() || box.centre().norm() < 1e-9) return box;  // no ray to the box
  Box out = box;
  const Eigen::Vector2d towards = box.centre().normalized();
  const double min_cos = std::cos(radians(max_angle_deg)) - 1e-12;  // 90 deg: every axis, the ray's normal too
  for (int i = 0; i < 2; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const Eigen::Vector2d a = axis(box.angle_rad, i);
    const auto uj = static_cast<std::size_t>(1 - i);
    if (std::abs(a.dot(towards)) < min_cos || box.hi[uj] - box.lo[uj] < min_width_m) continue;
    std::vector<std::pair<double, int>> along;  // (projection on a, points) of each cell, sorted along a
    along.reserve(cluster.size());
    for (const CellPoint& c : cluster) along.emplace_back(c.xz.dot(a), c.points);
    std::sort(along.begin(), along.end());
    // The projection at which `rank_points` points are reached, counted from one end of the sorted cells.
    auto ranked = [rank_points](auto first, auto last) {
      int count = 0;
      for (auto it = first; it != last; ++it)
        if ((count += it->second) >= rank_points) return it->first;
      return first->first;  // fewer points in all: the end stays
    };
    if (box.lo[ui] > 0) {  // the lo end faces the camera (the camera lies below it along a)
      const double v = ranked(along.begin(), along.end());
      if (v <= box.hi[ui]) out.lo[ui] = std::max(box.lo[ui], v);
    }
    if (box.hi[ui] < 0) {
      const double v = ranked(along.rbegin(), along.rend());
      if (v >= box.lo[ui]) out.hi[ui] = std::min(box.hi[ui], v);
    }
  }
  return out;
}

Eigen::Matrix2d stereo_covariance(const Eigen::Vector2d& p, const SensorView& view, const ObjectConfig& config) {
  const double range = std::max(p.norm(), 0.5);
  const Eigen::Vector2d ray = p / range, across(-ray.y(), ray.x());
  const double depth = std::max(p.y(), 0.5);
  const double sigma_ray = depth * depth * config.disparity_sigma_px / (view.baseline_m * view.focal_px);  // eq. 15
  const double sigma_across = range * config.edge_sigma_px / view.focal_px;
  const double floor = config.position_sigma_floor_m * config.position_sigma_floor_m;
  return (sigma_ray * sigma_ray) * ray * ray.transpose() + (sigma_across * sigma_across) * across * across.transpose() +
         floor * Eigen::Matrix2d::Identity();
}

EndsSeen ends_seen(const Cluster& cluster, const Box& box, const SensorView& view, const ObjectConfig& config) {
  EndsSeen out;
  const double margin = radians(config.view_edge_margin_deg);
  // x / z beyond these is within the margin of an edge (z > 0 in the view).
  const double tan_left = std::tan(std::atan(view.tan_left) + margin), tan_right = std::tan(std::atan(view.tan_right) - margin);
  const double band = std::max(2.0 * config.cell_m, 0.2);  // cells within this of an end belong to it
  const double range = std::max(box.centre().norm(), 0.5);
  const double oblique = std::sin(radians(config.side_view_min_deg));
  // Outward normals of the view's limits: its left and right edges, and its range (radial).
  const Eigen::Vector2d out_left = Eigen::Vector2d(-1.0, view.tan_left).normalized();
  const Eigen::Vector2d out_right = Eigen::Vector2d(1.0, -view.tan_right).normalized();
  constexpr double kFacing = 0.2;  // an end is cut by a limit its direction points out of, by this cosine
  for (int i = 0; i < 2; ++i) {
    const auto ui = static_cast<std::size_t>(i), uj = static_cast<std::size_t>(1 - i);
    const Eigen::Vector2d a = axis(box.angle_rad, i);
    bool cut_lo = false, cut_hi = false;
    for (const CellPoint& c : cluster) {
      const double p = c.xz.dot(a);
      const bool at_lo = p <= box.lo[ui] + band, at_hi = p >= box.hi[ui] - band;
      if (!at_lo && !at_hi) continue;
      const bool at_left = c.xz.x() < tan_left * c.xz.y(), at_right = c.xz.x() > tan_right * c.xz.y();
      // The limits this cell touches, and whether the end's direction (-a at lo, +a at hi) leaves through one.
      auto leaves = [&](const Eigen::Vector2d& direction) {
        return (at_left && direction.dot(out_left) > kFacing) || (at_right && direction.dot(out_right) > kFacing) ||
               (c.xz.norm() > view.max_range_m - 1.0 && direction.dot(c.xz.normalized()) > kFacing);
      };
      if (at_lo && leaves(-a)) cut_lo = true;
      if (at_hi && leaves(a)) cut_hi = true;
    }
    // The side along axis i that faces the camera lies at lo or hi of the other axis.
    const bool side_seen = (box.lo[uj] > 0 && box.lo[uj] / range > oblique) || (box.hi[uj] < 0 && -box.hi[uj] / range > oblique);
    out.seen[ui][0] = !cut_lo && (box.lo[ui] > 0 || side_seen);
    out.seen[ui][1] = !cut_hi && (box.hi[ui] < 0 || side_seen);
  }
  return out;
}

ReferenceMeasurement reference_measurement(const Cluster& cluster, double angle_rad, const std::array<double, 2>& extent,
                                           const SensorView& view, const ObjectConfig& config,
                                           const HeadOnFaces& faces, const std::array<bool, 2>& cut_along) {
  ReferenceMeasurement m;
  m.box = box_at(cluster, angle_rad, config.end_support_cells, config.cell_m);
  if (faces.ranked_ends)
    m.box = with_face_ends(cluster, m.box, config.face_end_rank_points, config.face_min_width_m, config.face_end_max_angle_deg);
  m.ends = ends_seen(cluster, m.box, view, config);
  for (int e = 0; e < 2; ++e)
    if (cut_along[static_cast<std::size_t>(e)]) m.ends.seen[0][static_cast<std::size_t>(e)] = false;
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  const Eigen::Vector2d mid = m.box.centre();
  for (int i = 0; i < 2; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const Eigen::Vector2d a = axis(angle_rad, i), b = axis(angle_rad, 1 - i);
    const double lo = m.box.lo[ui], hi = m.box.hi[ui];
    const double e = std::max(extent[ui], hi - lo);
    // Each end's noise is that of a point at the end, half way across the box; an end that faces
    // the camera head-on is a face whose pixels share one disparity, and SGBM's subpixel depth of
    // it is better than of a face seen obliquely (block matching assumes fronto-parallel patches).
    // Measured on 2,800 ends of seed 1's vehicles (docs/tracks.md, "Measurement noise"): faces
    // within 20 deg of head-on 0.17-0.28 px rms, oblique faces 0.38-1.27 px.
    ObjectConfig face = config, wide_face = config;
    face.disparity_sigma_px = config.face_disparity_sigma_px;
    wide_face.disparity_sigma_px = faces.wide_face_sigma_px > 0 ? faces.wide_face_sigma_px : config.face_disparity_sigma_px;
    const bool wide = m.box.hi[1 - ui] - m.box.lo[1 - ui] >= config.face_min_width_m;
    auto end_variance = [&](double s, bool facing) {
      const Eigen::Vector2d p = s * a + mid.dot(b) * b;
      const bool head_on = facing && std::abs(a.dot(p.normalized())) >= kHeadOnCos;
      return a.dot(stereo_covariance(p, view, !head_on ? config : wide ? wide_face : face) * a);
    };
    m.end_variance[ui] = {end_variance(lo, lo > 0), end_variance(hi, hi < 0)};
    const bool lo_seen = m.ends.seen[ui][0], hi_seen = m.ends.seen[ui][1];
    double c = 0.5 * (lo + hi);  // both ends seen, or neither
    if (lo_seen && !hi_seen) c = lo + 0.5 * e, m.anchor[ui] = -1;
    if (hi_seen && !lo_seen) c = hi - 0.5 * e, m.anchor[ui] = 1;
    centre += c * a;
  }
  m.centre = centre;
  return m;
}

}  // namespace pgt::objects
