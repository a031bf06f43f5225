#include "render/scene_mesh.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace pgt::render::mesh {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

constexpr double kPi = 3.14159265358979323846;

// Direction the light comes from (unit, world): high sun from the south-west, so that
// faces of different orientation get different but view-independent (Lambert) grey;
// both eyes therefore see the same shading.
const Vector3d kSun = Vector3d(0.35, 0.25, 0.9).normalized();

float lambert(const Vector3d& normal) {
  constexpr double kAmbient = 0.55;
  return static_cast<float>(kAmbient + (1.0 - kAmbient) * std::max(0.0, normal.dot(kSun)));
}

Vector2d left_normal(const Vector2d& direction) { return Vector2d(-direction.y(), direction.x()); }

struct Surface {
  float albedo;    // before shading
  float contrast;
  std::uint32_t seed;
  std::uint32_t id;
};

Vertex make_vertex(const Vector3d& p, const Vector2d& uv, float albedo, const Surface& s) {
  Vertex v{};
  v.position[0] = static_cast<float>(p.x());
  v.position[1] = static_cast<float>(p.y());
  v.position[2] = static_cast<float>(p.z());
  v.texcoord[0] = static_cast<float>(uv.x());
  v.texcoord[1] = static_cast<float>(uv.y());
  v.albedo = albedo;
  v.contrast = s.contrast;
  v.seed = s.seed;
  v.id = s.id;
  return v;
}

// Quad p0 p1 p2 p3 (in order around it) as two triangles, lit by `normal`.
void add_quad(std::vector<Vertex>& out, const std::array<Vector3d, 4>& p,
              const std::array<Vector2d, 4>& uv, const Vector3d& normal, const Surface& s) {
  const float albedo = s.albedo * lambert(normal);
  for (int i : {0, 1, 2, 0, 2, 3}) out.push_back(make_vertex(p[i], uv[i], albedo, s));
}

// A horizontal strip between two polylines of equal length at height z, texture
// coordinates = scene x/y (so pieces of the same surface line up seamlessly).
void add_flat_strip(std::vector<Vertex>& out, const Polyline& left, const Polyline& right, double z,
                    const Surface& s) {
  const std::size_t n = std::min(left.size(), right.size());
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const std::array<Vector2d, 4> q{left[i], right[i], right[i + 1], left[i + 1]};
    std::array<Vector3d, 4> p;
    for (int k = 0; k < 4; ++k) p[k] = Vector3d(q[k].x(), q[k].y(), z);
    add_quad(out, p, q, Vector3d::UnitZ(), s);
  }
}

// A vertical wall along a polyline from z0 to z1; `outward` = +1 faces left of the
// polyline's direction, -1 right. Texture coordinates: (arc length, height).
void add_wall(std::vector<Vertex>& out, const Polyline& line, double z0, double z1, double outward,
              const Surface& s) {
  double arc = 0;
  for (std::size_t i = 0; i + 1 < line.size(); ++i) {
    const Vector2d d = line[i + 1] - line[i];
    const double len = d.norm();
    if (len <= 0) continue;
    const Vector2d n2 = outward * left_normal(d / len);
    const Vector3d a0(line[i].x(), line[i].y(), z0), a1(line[i].x(), line[i].y(), z1);
    const Vector3d b0(line[i + 1].x(), line[i + 1].y(), z0), b1(line[i + 1].x(), line[i + 1].y(), z1);
    add_quad(out, {a0, b0, b1, a1},
             {Vector2d(arc, z0), Vector2d(arc + len, z0), Vector2d(arc + len, z1), Vector2d(arc, z1)},
             Vector3d(n2.x(), n2.y(), 0), s);
    arc += len;
  }
}

// The part of `line` between arc lengths s0 < s1.
Polyline sub_polyline(const Polyline& line, double s0, double s1) {
  Polyline out;
  double arc = 0;
  for (std::size_t i = 0; i + 1 < line.size(); ++i) {
    const Vector2d d = line[i + 1] - line[i];
    const double len = d.norm();
    const double a = arc, b = arc + len;
    arc = b;
    if (len <= 0 || b < s0 || a > s1) continue;
    if (out.empty()) out.push_back(line[i] + d * (std::max(s0, a) - a) / len);
    if (b <= s1) {
      out.push_back(line[i + 1]);
    } else {
      out.push_back(line[i] + d * (s1 - a) / len);
      break;
    }
  }
  return out;
}

// Distance from p to the polyline and the direction of the nearest segment.
std::pair<double, Vector2d> nearest_on_polyline(const Vector2d& p, const Polyline& line) {
  double best = std::numeric_limits<double>::infinity();
  Vector2d direction = Vector2d::Zero();
  for (std::size_t i = 0; i + 1 < line.size(); ++i) {
    const Vector2d d = line[i + 1] - line[i];
    const double len2 = d.squaredNorm();
    const double t = len2 > 0 ? std::clamp((p - line[i]).dot(d) / len2, 0.0, 1.0) : 0.0;
    const double distance = (p - (line[i] + t * d)).norm();
    if (distance < best) {
      best = distance;
      direction = d;
    }
  }
  return {best, direction};
}

Polyline dedupe(const Polyline& line) {
  Polyline out;
  for (const Vector2d& p : line)
    if (out.empty() || (p - out.back()).norm() > 1e-9) out.push_back(p);
  return out;
}

// A marking strip of `width` centred on `line` between arc lengths s0 and s1.
void add_marking(std::vector<Vertex>& out, const Polyline& line, double s0, double s1, double width) {
  const Polyline piece = sub_polyline(line, s0, s1);
  if (piece.size() < 2) return;
  const Surface paint{0.9f, 0.12f, kMarkingSeed, 0};
  add_flat_strip(out, offset_polyline(piece, 0.5 * width), offset_polyline(piece, -0.5 * width),
                 kMarkingZ, paint);
}

// Edge lines (solid) and lane separators (dashed) of every driving lane. An edge is a
// separator where the road continues beyond it in the same direction, i.e. a point 0.3 m
// outside the edge lies on another driving lane heading the same way; a separator is drawn
// by the lane whose LEFT edge it is, so that its dashes are not drawn twice. Edges to
// oncoming lanes stay solid (centre lines; both lanes draw the same line, same material).
void add_markings(std::vector<Vertex>& out, const World& world) {
  struct Lane {
    Polyline centre;
    double half_width;
    Eigen::AlignedBox2d box;  // grown by the half width
  };
  std::vector<Lane> road;
  for (const RoadLane& lane : world.lanes) {
    if (lane.is_sidewalk) continue;
    Lane l{dedupe(lane.centreline), 0.5 * lane.width_m, {}};
    if (l.centre.size() < 2) continue;
    for (const Vector2d& p : l.centre) l.box.extend(p);
    l.box.min().array() -= l.half_width;
    l.box.max().array() += l.half_width;
    road.push_back(std::move(l));
  }
  constexpr double kProbe = 0.3;  // metres outside the edge
  for (std::size_t i = 0; i < road.size(); ++i) {
    for (const double side : {+1.0, -1.0}) {
      const Polyline edge = offset_polyline(road[i].centre, side * road[i].half_width);
      // Per segment: does the road continue beyond this edge?
      std::vector<bool> shared;
      std::vector<double> start;  // arc length at each segment's start
      double arc = 0;
      for (std::size_t k = 0; k + 1 < edge.size(); ++k) {
        const Vector2d d = edge[k + 1] - edge[k];
        const double len = d.norm();
        const Vector2d mid = 0.5 * (edge[k] + edge[k + 1]);
        const Vector2d probe = len > 0 ? Vector2d(mid + side * kProbe * left_normal(d / len)) : mid;
        bool same_direction_beyond = false;
        for (std::size_t j = 0; j < road.size() && !same_direction_beyond; ++j) {
          if (j == i || !road[j].box.contains(probe)) continue;
          const auto [distance, direction] = nearest_on_polyline(probe, road[j].centre);
          // Beyond an edge to oncoming traffic the line stays solid (a centre line).
          same_direction_beyond = distance < road[j].half_width && direction.dot(d) > 0;
        }
        shared.push_back(same_direction_beyond);
        start.push_back(arc);
        arc += len;
      }
      start.push_back(arc);
      // Runs of equal kind.
      for (std::size_t k = 0; k < shared.size();) {
        std::size_t e = k;
        while (e < shared.size() && shared[e] == shared[k]) ++e;
        const double s0 = start[k], s1 = start[e];
        if (!shared[k]) {
          add_marking(out, edge, s0, s1, kEdgeLineWidth);
        } else if (side > 0) {
          // Dash phase from the edge's start, so it is fixed in the world.
          const double period = kDashLength + kDashGap;
          for (double d0 = std::floor(s0 / period) * period; d0 < s1; d0 += period) {
            const double a = std::max(s0, d0), b = std::min(s1, d0 + kDashLength);
            if (b > a) add_marking(out, edge, a, b, kSeparatorWidth);
          }
        }
        k = e;
      }
    }
  }
}

double signed_area(const Polyline& polygon) {
  double a = 0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Vector2d& p = polygon[i];
    const Vector2d& q = polygon[(i + 1) % polygon.size()];
    a += p.x() * q.y() - q.x() * p.y();
  }
  return 0.5 * a;
}

double cross(const Vector2d& a, const Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// Box part of an actor in its local frame: centre (x forward, y left), z range, sizes.
struct Part {
  double x, y, z0, z1, length, width;
  float albedo, contrast;
};

struct ActorFrame {
  Vector2d centre, forward, left;
  Vector2d to_scene(double x, double y) const { return centre + x * forward + y * left; }
};

void add_box(std::vector<Vertex>& out, const ActorFrame& f, const Part& part, std::uint32_t id,
             std::uint32_t part_index) {
  const double hx = 0.5 * part.length, hy = 0.5 * part.width;
  auto corner = [&](double sx, double sy, double z) {
    const Vector2d p = f.to_scene(part.x + sx * hx, part.y + sy * hy);
    return Vector3d(p.x(), p.y(), z);
  };
  const double z0 = part.z0, z1 = part.z1;
  const std::uint32_t part_seed = hash32(id, part_index);
  auto surface = [&](std::uint32_t face) {
    return Surface{part.albedo, part.contrast, hash32(part_seed, face), id};
  };
  const Vector3d fwd(f.forward.x(), f.forward.y(), 0), lft(f.left.x(), f.left.y(), 0);
  // Texture coordinates in metres on each face (local axes), so the texture moves with the actor.
  const double x0 = part.x - hx, x1 = part.x + hx, y0 = part.y - hy, y1 = part.y + hy;
  add_quad(out, {corner(1, -1, z0), corner(1, 1, z0), corner(1, 1, z1), corner(1, -1, z1)},
           {Vector2d(y0, z0), Vector2d(y1, z0), Vector2d(y1, z1), Vector2d(y0, z1)}, fwd, surface(0));
  add_quad(out, {corner(-1, 1, z0), corner(-1, -1, z0), corner(-1, -1, z1), corner(-1, 1, z1)},
           {Vector2d(y1, z0), Vector2d(y0, z0), Vector2d(y0, z1), Vector2d(y1, z1)}, -fwd, surface(1));
  add_quad(out, {corner(1, 1, z0), corner(-1, 1, z0), corner(-1, 1, z1), corner(1, 1, z1)},
           {Vector2d(x1, z0), Vector2d(x0, z0), Vector2d(x0, z1), Vector2d(x1, z1)}, lft, surface(2));
  add_quad(out, {corner(-1, -1, z0), corner(1, -1, z0), corner(1, -1, z1), corner(-1, -1, z1)},
           {Vector2d(x0, z0), Vector2d(x1, z0), Vector2d(x1, z1), Vector2d(x0, z1)}, -lft, surface(3));
  add_quad(out, {corner(-1, -1, z1), corner(1, -1, z1), corner(1, 1, z1), corner(-1, 1, z1)},
           {Vector2d(x0, y0), Vector2d(x1, y0), Vector2d(x1, y1), Vector2d(x0, y1)}, Vector3d::UnitZ(),
           surface(4));
  if (z0 > 0) {  // the underside is visible only when the part floats (vehicle body)
    add_quad(out, {corner(-1, 1, z0), corner(1, 1, z0), corner(1, -1, z0), corner(-1, -1, z0)},
             {Vector2d(x0, y1), Vector2d(x1, y1), Vector2d(x1, y0), Vector2d(x0, y0)},
             -Vector3d::UnitZ(), surface(5));
  }
}

// Octagonal prism of radius r centred on the actor, from 0 to height.
void add_prism(std::vector<Vertex>& out, const ActorFrame& f, double r, double height, std::uint32_t id,
               float albedo) {
  constexpr int kSides = 8;
  const Surface side{albedo, 0.6f, hash32(id, 100), id};
  const Surface top{albedo, 0.6f, hash32(id, 101), id};
  const double chord = 2 * r * std::sin(kPi / kSides);
  const Vector2d c = f.centre;
  for (int k = 0; k < kSides; ++k) {
    const double a0 = 2 * kPi * k / kSides, a1 = 2 * kPi * (k + 1) / kSides, am = 0.5 * (a0 + a1);
    const Vector2d p0 = f.to_scene(r * std::cos(a0), r * std::sin(a0));
    const Vector2d p1 = f.to_scene(r * std::cos(a1), r * std::sin(a1));
    const Vector2d n2 = (f.to_scene(std::cos(am), std::sin(am)) - c).normalized();
    add_quad(out,
             {Vector3d(p0.x(), p0.y(), 0), Vector3d(p1.x(), p1.y(), 0), Vector3d(p1.x(), p1.y(), height),
              Vector3d(p0.x(), p0.y(), height)},
             {Vector2d(k * chord, 0), Vector2d((k + 1) * chord, 0), Vector2d((k + 1) * chord, height),
              Vector2d(k * chord, height)},
             Vector3d(n2.x(), n2.y(), 0), side);
    const float lit = top.albedo * lambert(Vector3d::UnitZ());
    out.push_back(make_vertex(Vector3d(c.x(), c.y(), height), Vector2d(0, 0), lit, top));
    out.push_back(make_vertex(Vector3d(p0.x(), p0.y(), height), Vector2d(r * std::cos(a0), r * std::sin(a0)),
                              lit, top));
    out.push_back(make_vertex(Vector3d(p1.x(), p1.y(), height), Vector2d(r * std::cos(a1), r * std::sin(a1)),
                              lit, top));
  }
}

}  // namespace

void append_solid(std::vector<Vertex>& out, const ScenerySolid& solid, const Vector2d& origin) {
  if (solid.id == 0) throw std::invalid_argument("ScenerySolid.id must be > 0 (0 means road, ground or sky)");
  if (!(solid.height_m > 0) || !std::isfinite(solid.height_m))
    throw std::invalid_argument("ScenerySolid " + std::to_string(solid.id) + ": height must be > 0");
  Polyline ring;
  for (const Vector2d& p : solid.outline)
    if (ring.empty() || (p - origin - ring.back()).norm() > 1e-9) ring.push_back(p - origin);
  while (ring.size() > 1 && (ring.front() - ring.back()).norm() <= 1e-9) ring.pop_back();
  if (ring.size() < 3) return;
  const double area = signed_area(ring);
  if (area == 0) return;
  // Façade grey from the id, in the actors' range, so neighbouring buildings differ.
  const float paint = 0.35f + 0.4f * static_cast<float>(hash32(solid.id, 11) >> 8) / 16777216.0f;
  // Outward: to the right of the direction of travel around a counter-clockwise ring.
  const double outward = area > 0 ? -1.0 : 1.0;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const Surface wall{paint, 0.6f, hash32(solid.id, static_cast<std::uint32_t>(200 + i)), solid.id};
    add_wall(out, {ring[i], ring[(i + 1) % ring.size()]}, kGroundZ, solid.height_m, outward, wall);
  }
  const Surface roof{0.8f * paint, 0.6f, hash32(solid.id, 199), solid.id};
  const float lit = roof.albedo * lambert(Vector3d::UnitZ());
  for (const auto& t : triangulate_polygon(ring))
    for (int i : t)
      out.push_back(make_vertex(Vector3d(ring[i].x(), ring[i].y(), solid.height_m), ring[i], lit, roof));
}

std::uint32_t hash32(std::uint32_t a, std::uint32_t b) {
  // splitmix-style finaliser of the pair: deterministic, well mixed.
  std::uint64_t z = (static_cast<std::uint64_t>(a) << 32 | b) + 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  z ^= z >> 31;
  return static_cast<std::uint32_t>(z ^ (z >> 32));
}

Polyline offset_polyline(const Polyline& input, double offset) {
  const Polyline line = dedupe(input);
  const std::size_t n = line.size();
  Polyline out;
  if (n < 2) return out;
  out.reserve(n);
  std::vector<Vector2d> normals(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) normals[i] = left_normal((line[i + 1] - line[i]).normalized());
  for (std::size_t i = 0; i < n; ++i) {
    if (i == 0) {
      out.push_back(line[i] + offset * normals.front());
    } else if (i == n - 1) {
      out.push_back(line[i] + offset * normals.back());
    } else {
      const Vector2d sum = normals[i - 1] + normals[i];
      const double sum_norm = sum.norm();
      if (sum_norm < 1e-9) {  // the line turns back on itself
        out.push_back(line[i] + offset * normals[i]);
        continue;
      }
      const Vector2d m = sum / sum_norm;
      const double scale = std::min(4.0, 1.0 / std::max(1e-9, m.dot(normals[i])));
      out.push_back(line[i] + offset * scale * m);
    }
  }
  return out;
}

std::vector<std::array<int, 3>> triangulate_polygon(const Polyline& polygon) {
  std::vector<int> idx;
  for (int i = 0; i < static_cast<int>(polygon.size()); ++i) {
    if (!idx.empty() && (polygon[i] - polygon[idx.back()]).norm() < 1e-9) continue;
    idx.push_back(i);
  }
  while (idx.size() > 1 && (polygon[idx.front()] - polygon[idx.back()]).norm() < 1e-9) idx.pop_back();
  std::vector<std::array<int, 3>> tris;
  if (idx.size() < 3) return tris;
  Polyline pts;
  for (int i : idx) pts.push_back(polygon[i]);
  if (signed_area(pts) < 0) std::reverse(idx.begin(), idx.end());  // work counter-clockwise

  auto p = [&](int i) { return polygon[i]; };
  while (idx.size() > 3) {
    const std::size_t m = idx.size();
    bool clipped = false;
    for (std::size_t k = 0; k < m && !clipped; ++k) {
      const int a = idx[(k + m - 1) % m], b = idx[k], c = idx[(k + 1) % m];
      if (cross(p(b) - p(a), p(c) - p(b)) <= 1e-12) continue;  // reflex or degenerate corner
      bool empty = true;
      for (int q : idx) {
        if (q == a || q == b || q == c) continue;
        if (cross(p(b) - p(a), p(q) - p(a)) >= 0 && cross(p(c) - p(b), p(q) - p(b)) >= 0 &&
            cross(p(a) - p(c), p(q) - p(c)) >= 0) {
          empty = false;
          break;
        }
      }
      if (!empty) continue;
      tris.push_back({a, b, c});
      idx.erase(idx.begin() + static_cast<std::ptrdiff_t>(k));
      clipped = true;
    }
    if (!clipped) break;  // not simple: fan the rest below
  }
  for (std::size_t k = 1; k + 1 < idx.size(); ++k) tris.push_back({idx[0], idx[k], idx[k + 1]});
  return tris;
}

Eigen::AlignedBox2d ground_bounds(const World& world) {
  Eigen::AlignedBox2d box = world.bounds;
  if (box.isEmpty()) {
    for (const RoadLane& lane : world.lanes)
      for (const Vector2d& p : lane.centreline) box.extend(p);
    for (const auto& junction : world.junctions)
      for (const Vector2d& p : junction) box.extend(p);
  }
  if (box.isEmpty()) return box;
  box.min().array() -= world.ground_margin_m;
  box.max().array() += world.ground_margin_m;
  return box;
}

std::vector<Vertex> build_static_scene(const World& world_in, const Vector2d& origin) {
  // A network this bench can draw: every point finite and within kMaxSceneExtentM of the origin
  // (float vertices, and markings dashed every 9 m, along a lane of 1e300 m would never end).
  auto check = [&](const Vector2d& p, const char* what) {
    if (!p.allFinite() || !origin.allFinite())
      throw std::invalid_argument(std::string("render: a ") + what + " point is not a finite number");
    if ((p - origin).norm() > kMaxSceneExtentM)
      throw std::invalid_argument(std::string("render: a ") + what + " point lies " + std::to_string((p - origin).norm()) +
                                  " m from the scene's centre, more than the " + std::to_string(kMaxSceneExtentM) +
                                  " m this renderer draws in float precision");
  };
  for (const RoadLane& lane : world_in.lanes) {
    if (!std::isfinite(lane.width_m) || lane.width_m < 0 || lane.width_m > 1000)
      throw std::invalid_argument("render: a lane width of " + std::to_string(lane.width_m) + " m (0 to 1000 m)");
    for (const Vector2d& p : lane.centreline) check(p, "lane");
  }
  for (const auto& junction : world_in.junctions)
    for (const Vector2d& p : junction) check(p, "junction");

  // Work in scene coordinates throughout.
  World world = world_in;
  for (RoadLane& lane : world.lanes)
    for (Vector2d& p : lane.centreline) p -= origin;
  for (auto& junction : world.junctions)
    for (Vector2d& p : junction) p -= origin;
  if (!world.bounds.isEmpty()) world.bounds.translate(-origin);

  std::vector<Vertex> out;
  for (const ScenerySolid& solid : world_in.solids) append_solid(out, solid, origin);
  for (const ActorBox& fixture : world_in.fixtures) append_actor(out, fixture, origin);
  add_markings(out, world);

  const Surface sidewalk{0.62f, 0.35f, kSidewalkSeed, 0};
  const Surface kerb{0.55f, 0.4f, kKerbSeed, 0};
  const Surface road{0.36f, 0.55f, kRoadSeed, 0};
  for (const RoadLane& lane : world.lanes) {
    if (!lane.is_sidewalk) continue;
    const Polyline left = offset_polyline(lane.centreline, 0.5 * lane.width_m);
    const Polyline right = offset_polyline(lane.centreline, -0.5 * lane.width_m);
    add_flat_strip(out, left, right, kSidewalkZ, sidewalk);
    add_wall(out, left, kGroundZ, kSidewalkZ, +1, kerb);
    add_wall(out, right, kGroundZ, kSidewalkZ, -1, kerb);
  }
  for (const RoadLane& lane : world.lanes) {
    if (lane.is_sidewalk) continue;
    add_flat_strip(out, offset_polyline(lane.centreline, 0.5 * lane.width_m),
                   offset_polyline(lane.centreline, -0.5 * lane.width_m), kRoadZ, road);
  }
  for (const auto& junction : world.junctions) {
    const float albedo = road.albedo * lambert(Vector3d::UnitZ());
    for (const auto& t : triangulate_polygon(junction))
      for (int i : t)
        out.push_back(make_vertex(Vector3d(junction[i].x(), junction[i].y(), kRoadZ), junction[i], albedo, road));
  }
  const Eigen::AlignedBox2d g = ground_bounds(world);
  if (!g.isEmpty()) {
    const Surface ground{0.5f, 0.6f, kGroundSeed, 0};
    const Vector2d a = g.min(), c = g.max(), b(c.x(), a.y()), d(a.x(), c.y());
    add_quad(out, {Vector3d(a.x(), a.y(), kGroundZ), Vector3d(b.x(), b.y(), kGroundZ),
                   Vector3d(c.x(), c.y(), kGroundZ), Vector3d(d.x(), d.y(), kGroundZ)},
             {a, b, c, d}, Vector3d::UnitZ(), ground);
  }
  return out;
}

void append_actor(std::vector<Vertex>& out, const ActorBox& actor, const Vector2d& origin) {
  if (actor.id == 0) throw std::invalid_argument("ActorBox.id must be > 0 (0 means road, ground or sky)");
  if (!(actor.length_m > 0 && actor.width_m > 0 && actor.height_m > 0))
    throw std::invalid_argument("ActorBox " + std::to_string(actor.id) + ": dimensions must be > 0");
  const ActorFrame f{Vector2d(actor.x, actor.y) - origin,
                     Vector2d(std::cos(actor.heading_rad), std::sin(actor.heading_rad)),
                     Vector2d(-std::sin(actor.heading_rad), std::cos(actor.heading_rad))};
  const double L = actor.length_m, W = actor.width_m, H = actor.height_m;
  // Per-actor paint: grey in [0.3, 0.75] from the id, so neighbouring actors differ.
  const float paint = 0.3f + 0.45f * static_cast<float>(hash32(actor.id, 7) >> 8) / 16777216.0f;
  switch (actor.shape) {
    case ActorShape::kBox:
      add_box(out, f, {0, 0, 0, H, L, W, paint, 0.6f}, actor.id, 0);
      break;
    case ActorShape::kPole:
      add_prism(out, f, 0.5 * std::min(L, W), H, actor.id, paint);
      break;
    case ActorShape::kPedestrian:
      add_box(out, f, {0, 0, 0, 0.47 * H, 0.55 * L, 0.7 * W, 0.3f, 0.7f}, actor.id, 0);      // legs
      add_box(out, f, {0, 0, 0.47 * H, 0.84 * H, L, W, paint, 0.6f}, actor.id, 1);         // torso
      add_box(out, f, {0, 0, 0.86 * H, H, 0.5 * L, 0.45 * W, 0.55f, 0.5f}, actor.id, 2);  // head
      break;
    case ActorShape::kVehicle: {
      const double r = std::min({0.35, 0.25 * H, 0.18 * L});  // wheel radius, m
      const double wheel_w = std::min(0.25, 0.2 * W);
      const double axle = std::max(r, 0.5 * L - 1.4 * r);
      const double body_top = std::max(0.6 * r + 0.1, 0.55 * H);
      std::uint32_t part = 0;
      for (const double sx : {-1.0, 1.0})
        for (const double sy : {-1.0, 1.0})
          add_box(out, f, {sx * axle, sy * (0.5 * W - 0.5 * wheel_w), 0, 2 * r, 2 * r, wheel_w, 0.2f, 0.8f},
                  actor.id, part++);
      // The body is 4 % narrower than the box so the wheels' outer faces are not coplanar with it.
      add_box(out, f, {0, 0, 0.6 * r, body_top, L, 0.96 * W, paint, 0.55f}, actor.id, part++);
      add_box(out, f, {-0.08 * L, 0, body_top, H, 0.55 * L, 0.86 * W, 0.5f * paint + 0.1f, 0.6f}, actor.id,
              part++);
      break;
    }
  }
}

}  // namespace pgt::render::mesh
