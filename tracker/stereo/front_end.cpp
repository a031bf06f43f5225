#include "tracker/stereo/front_end.h"

#include <chrono>

namespace pgt::stereo {
namespace {

class Stopwatch {
 public:
  double lap_ms() {
    const auto now = std::chrono::steady_clock::now();
    const double ms = std::chrono::duration<double, std::milli>(now - start_).count();
    start_ = now;
    return ms;
  }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace

StereoFrontEnd::StereoFrontEnd(const StereoCamera& camera, const StereoConfig& config,
                               const grid::GridGeometry& geometry)
    : camera_(camera),
      config_(config),
      geometry_(geometry),
      in_view_(field_of_view(camera, geometry, config)),
      matcher_(camera, config) {
  if (geometry.rows <= 0 || geometry.cols <= 0 || !(geometry.cell_size_m > 0.0)) {
    throw StereoError("stereo: the grid geometry needs positive rows, cols and cell_size_m");
  }
}

FrameResult StereoFrontEnd::process(const SensorImages& images, std::uint64_t noise_seed) {
  return config_.sensor == Sensor::kIdeal ? process_depth(images.depth, noise_seed)
                                          : process_stereo(images.left, images.right);
}

FrameResult StereoFrontEnd::process_stereo(const cv::Mat& left, const cv::Mat& right) {
  FrameResult result;
  result.sensor = Sensor::kStereo;
  Stopwatch clock;
  try {
    result.disparity = matcher_.compute(left, right);
  } catch (const cv::Exception& e) {
    // OpenCV's text spans lines and names its own source; one line naming the stage instead.
    std::string what = e.msg;
    for (char& c : what) c = c == '\n' ? ' ' : c;
    throw StereoError("stereo: SGBM refused the images (" + what + ")");
  }
  result.timings.disparity_ms = clock.lap_ms();
  result.points = points_from_disparity(result.disparity, camera_, config_);
  result.timings.points_ms = clock.lap_ms();
  return finish(std::move(result));
}

FrameResult StereoFrontEnd::process_depth(const cv::Mat& depth, std::uint64_t noise_seed) {
  FrameResult result;
  result.sensor = Sensor::kIdeal;
  Stopwatch clock;
  result.points = points_from_depth(depth, camera_, config_.ideal_sigma_d_px, noise_seed);
  result.timings.points_ms = clock.lap_ms();
  return finish(std::move(result));
}

FrameResult StereoFrontEnd::finish(FrameResult result) {
  Stopwatch clock;
  result.road = fit_road(result.points, config_);
  result.timings.road_ms = clock.lap_ms();
  result.elevation = build_elevation_map(result.points, result.road, geometry_, config_);
  result.timings.elevation_ms = clock.lap_ms();
  result.grid = obstacle_grid(result.elevation, camera_, config_, in_view_);
  result.timings.grid_ms = clock.lap_ms();
  return result;
}

}  // namespace pgt::stereo
