#include "evaluation/scenario/work_limits.h"

#include <algorithm>
#include <cstdio>
#include <string>

namespace pgt::eval {
namespace {

// "40 s", "12 min", "3.1 h", "9.5 days", "2.6 years": three significant figures.
std::string duration_text(double seconds) {
  struct Unit {
    double seconds;
    const char* name;
  };
  static const Unit units[] = {{365.25 * 86400, "years"}, {86400, "days"}, {3600, "h"}, {60, "min"}, {1, "s"}};
  for (const Unit& u : units) {
    if (seconds < u.seconds && u.seconds > 1) continue;
    char text[64];
    std::snprintf(text, sizeof text, "%.3g %s", seconds / u.seconds, u.name);
    return text;
  }
  return "0 s";
}

// "190 kB", "2.1 GB", "190 TB": three significant figures.
std::string bytes_text(double bytes) {
  static const char* const names[] = {"B", "kB", "MB", "GB", "TB", "PB", "EB"};
  int i = 0;
  while (bytes >= 1000 && i < 6) bytes /= 1000, ++i;
  char text[64];
  std::snprintf(text, sizeof text, "%.3g %s", bytes, names[i]);
  return text;
}

std::string whole(long long n) { return std::to_string(n); }

}  // namespace

std::optional<std::string> frames_beyond_limit(long long frames) {
  if (frames <= WorkLimits::kMaxFrames) return std::nullopt;
  return whole(frames) + " frames is beyond the limit of " + whole(WorkLimits::kMaxFrames) +
         " (docs/limits.md): about " + duration_text(frames * WorkCosts::kFrameSeconds) + " at " +
         duration_text(WorkCosts::kFrameSeconds) + " a frame and " + bytes_text(frames * WorkCosts::kCacheBytesPerFrame) +
         " of sensor cache";
}

std::optional<std::string> pixels_beyond_limit(const stereo::StereoCamera& camera, int num_disparities) {
  const long long pixels = static_cast<long long>(camera.width) * camera.height;
  if (pixels <= WorkLimits::kMaxPixels) return std::nullopt;
  // Rendering and SGBM scale with the pixels (SGBM also with the disparities searched).
  const double scale = static_cast<double>(pixels) / (640.0 * 480.0) * std::max(1.0, num_disparities / 64.0);
  return "camera.width " + whole(camera.width) + " x camera.height " + whole(camera.height) + " = " + whole(pixels) +
         " pixels is beyond the limit of " + whole(WorkLimits::kMaxPixels) + " (docs/limits.md): about " +
         duration_text(scale * WorkCosts::kFrameSeconds) + " a frame";
}

std::optional<params::ParameterError> work_beyond_limits(const stereo::StereoConfig& stereo,
                                                         const grid::TrackerConfig& tracker) {
  const long long tests = static_cast<long long>(stereo.road_ransac_iterations) * stereo.road_ransac_sample_points;
  if (tests > WorkLimits::kMaxRansacTestsPerFrame) {
    return params::ParameterError{
        "stereo.road_ransac_iterations",
        whole(stereo.road_ransac_iterations) + " x stereo.road_ransac_sample_points " +
            whole(stereo.road_ransac_sample_points) + " = " + whole(tests) + " point tests a frame is beyond the limit of " +
            whole(WorkLimits::kMaxRansacTestsPerFrame) + " (docs/limits.md): about " +
            duration_text(tests * WorkCosts::kRansacTestSeconds) + " a frame"};
  }
  const long long particles =
      static_cast<long long>(tracker.grid.rows) * tracker.grid.cols * tracker.particles_per_cell;
  if (particles > WorkLimits::kMaxParticles) {
    return params::ParameterError{
        "tracker.particles_per_cell",
        whole(tracker.particles_per_cell) + " x tracker.grid.rows " + whole(tracker.grid.rows) + " x tracker.grid.cols " +
            whole(tracker.grid.cols) + " = " + whole(particles) + " particles is beyond the limit of " +
            whole(WorkLimits::kMaxParticles) + " (docs/limits.md): about " +
            bytes_text(particles * WorkCosts::kParticleBytes) + " of memory"};
  }
  return std::nullopt;
}

}  // namespace pgt::eval
