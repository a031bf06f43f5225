#pragma once
// Analytical stereo-like scenes for the reconstruction tests and benchmark: boxes sampled on
// the vertical faces the camera at the origin can see (what dense stereo returns), and
// tracking-grid cells painted with the velocity of the object whose points fall in them.
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "tracker/grid/cell_estimates.h"

namespace pgt::recon::test {

constexpr float kPi = 3.14159265358979f;

struct Box {
  Eigen::Vector2f centre_xz = Eigen::Vector2f::Zero();
  float heading_deg = 0.0f;  // direction of the length axis, atan2(dz, dx)
  float length_m = 4.0f;
  float width_m = 1.8f;
  float height_m = 1.5f;
};

// Points on the faces of `box` whose outward normal faces the origin. Horizontal and
// vertical spacing is `spacing_m`, or the pixel footprint range / focal_px when focal_px > 0
// (the density of dense stereo). Gaussian noise of sigma noise_m is added to x and z.
inline std::vector<Eigen::Vector3f> visible_face_points(const Box& box, float spacing_m, float noise_m,
                                                        std::mt19937& rng, float focal_px = 0.0f,
                                                        float bottom_m = 0.25f) {
  const float a = box.heading_deg * kPi / 180.0f;
  const Eigen::Vector2f u(std::cos(a), std::sin(a));
  const Eigen::Vector2f w(-u.y(), u.x());
  struct Face { Eigen::Vector2f centre, along, normal; float extent; };
  const Face faces[4] = {
      {box.centre_xz + 0.5f * box.length_m * u, w, u, box.width_m},
      {box.centre_xz - 0.5f * box.length_m * u, w, -u, box.width_m},
      {box.centre_xz + 0.5f * box.width_m * w, u, w, box.length_m},
      {box.centre_xz - 0.5f * box.width_m * w, u, -w, box.length_m},
  };
  std::normal_distribution<float> noise(0.0f, noise_m);
  std::vector<Eigen::Vector3f> out;
  for (const Face& f : faces) {
    if (f.normal.dot(f.centre) >= 0.0f) continue;  // facing away from the camera
    const float step = focal_px > 0.0f ? f.centre.norm() / focal_px : spacing_m;
    for (float s = -0.5f * f.extent; s <= 0.5f * f.extent; s += step) {
      const Eigen::Vector2f p = f.centre + s * f.along;
      for (float y = bottom_m; y <= box.height_m; y += step) {
        const float nx = noise_m > 0.0f ? noise(rng) : 0.0f;
        const float nz = noise_m > 0.0f ? noise(rng) : 0.0f;
        out.emplace_back(p.x() + nx, y, p.y() + nz);
      }
    }
  }
  return out;
}

inline grid::CellEstimates empty_cells() {
  grid::CellEstimates cells;
  cells.resize(grid::GridGeometry{});
  return cells;
}

// Gives every tracking cell holding one of `points` the velocity (vx, vz) (m/s), with
// optional per-cell orientation noise (uniform ± orientation_noise_deg) and speed noise.
// has_velocity 0 paints "no information".
inline void paint_velocity(grid::CellEstimates& cells, const std::vector<Eigen::Vector3f>& points, float vx,
                           float vz, bool has_velocity = true, float orientation_noise_deg = 0.0f,
                           float speed_noise_mps = 0.0f, std::mt19937* rng = nullptr) {
  for (const Eigen::Vector3f& p : points) {
    const auto cell = cells.geometry.cell_of(p.x(), p.z());
    if (!cell) continue;
    const auto c = static_cast<std::size_t>(*cell);
    float cvx = vx, cvz = vz;
    if (rng != nullptr && (orientation_noise_deg > 0.0f || speed_noise_mps > 0.0f)) {
      std::uniform_real_distribution<float> da(-orientation_noise_deg, orientation_noise_deg);
      std::uniform_real_distribution<float> ds(-speed_noise_mps, speed_noise_mps);
      const float speed = std::hypot(vx, vz) + ds(*rng);
      const float angle = std::atan2(vz, vx) + da(*rng) * kPi / 180.0f;
      cvx = speed * std::cos(angle);
      cvz = speed * std::sin(angle);
    }
    cells.vx[c] = cvx;
    cells.vz[c] = cvz;
    cells.has_velocity[c] = has_velocity ? 1 : 0;
    cells.dynamic[c] = has_velocity && std::hypot(cvx, cvz) > 0.5f ? 1 : 0;
    cells.occupancy[c] = 1.0f;
  }
}

inline void append(std::vector<Eigen::Vector3f>& to, const std::vector<Eigen::Vector3f>& from) {
  to.insert(to.end(), from.begin(), from.end());
}

// Distance along the ray origin + t * dir (ego frame) to the first hit of a vertical box
// standing on the road, or a negative number when the ray misses it.
inline float ray_box(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir, const Box& box) {
  const float a = box.heading_deg * kPi / 180.0f;
  const Eigen::Vector2f u(std::cos(a), std::sin(a)), w(-u.y(), u.x());
  const Eigen::Vector2f o(origin.x() - box.centre_xz.x(), origin.z() - box.centre_xz.y());
  const Eigen::Vector2f d(dir.x(), dir.z());
  const float lo[3] = {-0.5f * box.length_m, -0.5f * box.width_m, 0.0f};
  const float hi[3] = {0.5f * box.length_m, 0.5f * box.width_m, box.height_m};
  const float oo[3] = {o.dot(u), o.dot(w), origin.y()};
  const float dd[3] = {d.dot(u), d.dot(w), dir.y()};
  float t_near = 0.0f, t_far = 1e9f;
  for (int k = 0; k < 3; ++k) {
    if (std::fabs(dd[k]) < 1e-9f) {
      if (oo[k] < lo[k] || oo[k] > hi[k]) return -1.0f;
      continue;
    }
    float t0 = (lo[k] - oo[k]) / dd[k], t1 = (hi[k] - oo[k]) / dd[k];
    if (t0 > t1) std::swap(t0, t1);
    t_near = std::max(t_near, t0);
    t_far = std::min(t_far, t1);
    if (t_near > t_far) return -1.0f;
  }
  return t_near > 0.0f ? t_near : -1.0f;
}

// A typical urban frame as a 640x480 stereo camera (focal 600 px, 1.3 m above the road,
// no pitch) sees it: one point per pixel on the nearest surface (occlusion included),
// range noise of 0.5% of the distance. Road up to 40 m, three vehicles ahead (one partly
// hidden by the leader), two parked vehicles, one crossing at 135°, four pedestrians (one not yet tracked), building fronts
// beyond the tracking grid. Returns the points and fills `cells` with the actors' motion.
inline std::vector<Eigen::Vector3f> urban_frame(grid::CellEstimates& cells, std::mt19937& rng) {
  cells = empty_cells();
  struct Actor { Box box; float vx, vz; bool known; };
  const Actor actors[] = {
      {{{0.0f, 18.0f}, 90.0f, 4.5f, 1.8f, 1.5f}, 0.0f, 8.0f, true},     // leader, outgoing
      {{{-3.5f, 20.0f}, 90.0f, 4.5f, 1.8f, 1.5f}, 0.0f, -10.0f, true},  // incoming
      {{{-1.8f, 34.0f}, 90.0f, 4.5f, 1.8f, 1.6f}, 0.0f, 6.0f, true},    // outgoing, partly hidden
      {{{-5.5f, 8.0f}, 90.0f, 4.2f, 1.8f, 1.5f}, 0.0f, 0.0f, true},     // parked
      {{{5.5f, 14.0f}, 90.0f, 4.2f, 1.8f, 1.5f}, 0.0f, 0.0f, true},     // parked
      {{{3.0f, 10.0f}, 135.0f, 4.5f, 1.8f, 1.5f}, -5.0f, 5.0f, true},   // crossing at 135°
      {{{-2.0f, 6.0f}, 0.0f, 0.5f, 0.4f, 1.75f}, 1.4f, 0.0f, true},     // pedestrians
      {{{-1.3f, 6.2f}, 0.0f, 0.5f, 0.4f, 1.7f}, -1.3f, 0.0f, true},
      {{{4.0f, 9.0f}, 90.0f, 0.5f, 0.4f, 1.8f}, 0.0f, 0.0f, true},
      {{{-4.5f, 16.0f}, 90.0f, 0.5f, 0.4f, 1.7f}, 0.0f, 1.2f, false},   // no velocity yet
      {{{-8.5f, 25.0f}, 90.0f, 40.0f, 1.0f, 8.0f}, 0.0f, 0.0f, false},  // building fronts
      {{{8.5f, 25.0f}, 90.0f, 40.0f, 1.0f, 8.0f}, 0.0f, 0.0f, false},
  };
  constexpr int kActors = sizeof(actors) / sizeof(actors[0]);
  constexpr float kFocalPx = 600.0f;
  const Eigen::Vector3f camera(0.0f, 1.3f, 0.0f);
  std::normal_distribution<float> range_noise(0.0f, 1.0f);
  std::vector<Eigen::Vector3f> points;
  std::vector<std::vector<Eigen::Vector3f>> actor_points(kActors);
  for (int v = 0; v < 480; ++v) {
    for (int u = 0; u < 640; ++u) {
      const Eigen::Vector3f dir((static_cast<float>(u) - 320.0f) / kFocalPx,
                                -(static_cast<float>(v) - 240.0f) / kFocalPx, 1.0f);
      float t_best = dir.y() < 0.0f ? -camera.y() / dir.y() : 1e9f;  // the road plane
      if (t_best * dir.z() > 40.0f) t_best = 1e9f;                  // no texture beyond 40 m
      int hit = -1;
      for (int k = 0; k < kActors; ++k) {
        const float t = ray_box(camera, dir, actors[k].box);
        if (t > 0.0f && t < t_best) t_best = t, hit = k;
      }
      if (t_best >= 1e9f) continue;
      const float t = t_best * (1.0f + 0.005f * range_noise(rng));  // stereo error along the ray
      const Eigen::Vector3f p = camera + t * dir;
      points.push_back(p);
      if (hit >= 0) actor_points[static_cast<std::size_t>(hit)].push_back(p);
    }
  }
  for (int k = 0; k < kActors; ++k) {
    const Actor& a = actors[k];
    if (a.known) paint_velocity(cells, actor_points[static_cast<std::size_t>(k)], a.vx, a.vz, true, 3.0f, 0.3f, &rng);
  }
  return points;
}

}  // namespace pgt::recon::test
