#include "tests/tracker/stereo/analytic_world.h"

#include <cmath>
#include <limits>

#include <Eigen/Geometry>

namespace pgt::stereo::testing {
namespace {

std::uint32_t hash(std::int64_t x, std::int64_t y, std::int64_t z, std::uint32_t seed) {
  std::uint64_t h = static_cast<std::uint64_t>(x) * 0x9E3779B97F4A7C15ull ^
                    static_cast<std::uint64_t>(y) * 0xC2B2AE3D27D4EB4Full ^
                    static_cast<std::uint64_t>(z) * 0x165667B19E3779F9ull ^ seed;
  h ^= h >> 31;
  h *= 0xBF58476D1CE4E5B9ull;
  h ^= h >> 29;
  return static_cast<std::uint32_t>(h >> 32);
}

double smooth(double t) { return t * t * (3.0 - 2.0 * t); }

// Trilinear value noise in [0, 1] on a unit lattice.
double value_noise(const Eigen::Vector3d& p, std::uint32_t seed) {
  const Eigen::Vector3d f(std::floor(p.x()), std::floor(p.y()), std::floor(p.z()));
  const auto ix = static_cast<std::int64_t>(f.x()), iy = static_cast<std::int64_t>(f.y()),
             iz = static_cast<std::int64_t>(f.z());
  const double tx = smooth(p.x() - f.x()), ty = smooth(p.y() - f.y()), tz = smooth(p.z() - f.z());
  auto v = [&](int dx, int dy, int dz) { return hash(ix + dx, iy + dy, iz + dz, seed) / 4294967295.0; };
  auto lerp = [](double a, double b, double t) { return a + (b - a) * t; };
  return lerp(lerp(lerp(v(0, 0, 0), v(1, 0, 0), tx), lerp(v(0, 1, 0), v(1, 1, 0), tx), ty),
              lerp(lerp(v(0, 0, 1), v(1, 0, 1), tx), lerp(v(0, 1, 1), v(1, 1, 1), tx), ty), tz);
}

// Octaves of wavelength 0.04·2^k m; an octave fades out once its wavelength drops below
// ~3 pixel footprints, which keeps the image band-limited (no aliasing) at every range.
double texture(const Eigen::Vector3d& p, double footprint_m, std::uint32_t seed) {
  double sum = 0.0, weight_sum = 0.0;
  for (int k = 0; k < 7; ++k) {
    const double wavelength = 0.04 * std::pow(2.0, k);
    const double fade = std::clamp((wavelength / footprint_m - 3.0) / 3.0, 0.0, 1.0);
    const double amplitude = 1.0;  // equal octaves: contrast at every scale SGBM matches
    if (fade > 0.0) sum += fade * amplitude * (value_noise(p / wavelength, seed + 101u * k) - 0.5);
    weight_sum += amplitude;
  }
  return 128.0 + 4.0 * 110.0 * sum / weight_sum;
}

struct Hit {
  double t = std::numeric_limits<double>::infinity();
  int object = -1;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
};

Hit cast(const World& world, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir) {
  Hit best;
  if (world.road && dir.y() < 0.0) {
    const double t = -origin.y() / dir.y();
    if (t > 0.0) best = {t, 0, Eigen::Vector3d::UnitY()};
  }
  for (std::size_t k = 0; k < world.boxes.size(); ++k) {
    const Box& box = world.boxes[k];
    double t_near = -std::numeric_limits<double>::infinity(), t_far = std::numeric_limits<double>::infinity();
    int axis_near = -1;
    bool miss = false;
    for (int a = 0; a < 3 && !miss; ++a) {
      if (std::abs(dir[a]) < 1e-12) {
        miss = origin[a] < box.min[a] || origin[a] > box.max[a];
        continue;
      }
      double t0 = (box.min[a] - origin[a]) / dir[a], t1 = (box.max[a] - origin[a]) / dir[a];
      if (t0 > t1) std::swap(t0, t1);
      if (t0 > t_near) {
        t_near = t0;
        axis_near = a;
      }
      t_far = std::min(t_far, t1);
      miss = t_near > t_far;
    }
    if (miss || axis_near < 0 || t_near <= 0.0 || t_near >= best.t) continue;
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    n[axis_near] = dir[axis_near] > 0.0 ? -1.0 : 1.0;
    best = {t_near, static_cast<int>(k) + 1, n};
  }
  return best;
}

}  // namespace

RenderedPair render(const World& world, const StereoCamera& camera) {
  // Ego ← camera: flip camera y (down) to ego y (up), then pitch the forward axis down by θ.
  const double pitch = camera.pitch_deg * M_PI / 180.0;
  const Eigen::Matrix3d rotation =
      Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitX()).toRotationMatrix() * Eigen::Vector3d(1, -1, 1).asDiagonal();
  const Eigen::Vector3d left_origin(0.0, camera.height_m, 0.0);
  const Eigen::Vector3d right_origin = left_origin + rotation * Eigen::Vector3d(camera.baseline_m, 0.0, 0.0);
  const double cx = camera.cx ? *camera.cx : 0.5 * (camera.width - 1);
  const double cy = camera.cy ? *camera.cy : 0.5 * (camera.height - 1);

  RenderedPair out;
  out.left.create(camera.height, camera.width, CV_8UC1);
  out.right.create(camera.height, camera.width, CV_8UC1);
  out.depth.create(camera.height, camera.width, CV_32FC1);
  out.hit.create(camera.height, camera.width, CV_32FC3);
  out.object.create(camera.height, camera.width, CV_32SC1);
  for (int eye = 0; eye < 2; ++eye) {
    const Eigen::Vector3d& origin = eye == 0 ? left_origin : right_origin;
    cv::Mat& image = eye == 0 ? out.left : out.right;
    for (int v = 0; v < camera.height; ++v) {
      for (int u = 0; u < camera.width; ++u) {
        // Camera-frame ray with unit z: the ray parameter t is the depth along the axis.
        const Eigen::Vector3d dir = rotation * Eigen::Vector3d((u - cx) / camera.focal_px, (v - cy) / camera.focal_px, 1.0);
        const Hit hit = cast(world, origin, dir);
        double grey = 200.0;  // uniform sky: nothing for SGBM to match
        if (hit.object >= 0) {
          const Eigen::Vector3d p = origin + hit.t * dir;
          // Isotropic texture, anisotropic footprint: a grazing surface (the far road) is
          // foreshortened along the view only, so filter by the geometric mean of both axes.
          const double incidence = std::max(0.05, std::abs(hit.normal.dot(dir.normalized())));
          const double footprint = hit.t * dir.norm() / camera.focal_px / std::sqrt(incidence);
          grey = texture(p, footprint, world.texture_seed + 13u * static_cast<std::uint32_t>(hit.object));
          if (eye == 0) out.hit.at<cv::Vec3f>(v, u) = cv::Vec3f(float(p.x()), float(p.y()), float(p.z()));
        } else if (eye == 0) {
          const float nan = std::numeric_limits<float>::quiet_NaN();
          out.hit.at<cv::Vec3f>(v, u) = cv::Vec3f(nan, nan, nan);
        }
        image.at<std::uint8_t>(v, u) = cv::saturate_cast<std::uint8_t>(grey);
        if (eye == 0) {
          out.depth.at<float>(v, u) = static_cast<float>(hit.t);
          out.object.at<int>(v, u) = hit.object;
        }
      }
    }
  }
  return out;
}

}  // namespace pgt::stereo::testing
