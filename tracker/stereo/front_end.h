#pragma once
// The stereo front end composed: images (or the rendered depth) → points → road → elevation
// map → raw obstacle grid with the camera's field of view. Steps live in disparity.h,
// points.h, road.h and elevation_map.h as free functions; this only sequences and times them.
#include <cstdint>

#include <opencv2/core.hpp>

#include "tracker/grid/grid_geometry.h"
#include "tracker/grid/measurement.h"
#include "tracker/stereo/disparity.h"
#include "tracker/stereo/elevation_map.h"
#include "tracker/stereo/points.h"
#include "tracker/stereo/road.h"
#include "tracker/stereo/stereo_config.h"

namespace pgt::stereo {

// Wall time of each step of one frame, milliseconds (steady clock).
struct StepTimings {
  double disparity_ms = 0.0;  // SGBM (stereo) or depth → disparity with noise (ideal: inside points_ms)
  double points_ms = 0.0;
  double road_ms = 0.0;
  double elevation_ms = 0.0;
  double grid_ms = 0.0;
  double total_ms() const { return disparity_ms + points_ms + road_ms + elevation_ms + grid_ms; }
};

struct FrameResult {
  Sensor sensor = Sensor::kStereo;
  grid::MeasurementGrid grid;  // the tracker's measurement (occupied + in_view)
  PointCloud points;           // ego-frame points with their left-image pixels
  RoadPlane road;
  ElevationMap elevation;
  cv::Mat disparity;           // CV_16S, 4 fractional bits; empty for the ideal sensor
  StepTimings timings;
};

// What one frame offers; the sensor picks what it reads (stereo: left/right, ideal: depth).
struct SensorImages {
  cv::Mat left;   // CV_8UC1
  cv::Mat right;  // CV_8UC1
  cv::Mat depth;  // CV_32FC1, metres along the left optical axis, +inf where nothing was hit
};

class StereoFrontEnd {
 public:
  // Validates both configs (StereoError naming the field) and computes the field of view.
  StereoFrontEnd(const StereoCamera& camera, const StereoConfig& config, const grid::GridGeometry& geometry = {});

  // The configured sensor (config.sensor). noise_seed seeds the ideal sensor's disparity
  // noise; give each frame its own (e.g. run seed combined with the frame index).
  FrameResult process(const SensorImages& images, std::uint64_t noise_seed = 0);
  FrameResult process_stereo(const cv::Mat& left, const cv::Mat& right);
  FrameResult process_depth(const cv::Mat& depth, std::uint64_t noise_seed = 0);

  const StereoCamera& camera() const { return camera_; }
  const StereoConfig& config() const { return config_; }
  const std::vector<std::uint8_t>& in_view() const { return in_view_; }

 private:
  FrameResult finish(FrameResult result);

  StereoCamera camera_;
  StereoConfig config_;
  grid::GridGeometry geometry_;
  std::vector<std::uint8_t> in_view_;
  DisparityMatcher matcher_;
};

}  // namespace pgt::stereo
