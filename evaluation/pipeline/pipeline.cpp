#include "evaluation/pipeline/pipeline.h"

#include <chrono>
#include <sstream>

#include "evaluation/pipeline/world_conversion.h"

namespace pgt::eval {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

template <typename T>
std::string text(T value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

std::optional<std::string> set_evaluation_parameter(EvaluationConfig& c, const std::string& key, const std::string& value) {
  auto number = [&](auto& field) -> std::optional<std::string> {
    std::istringstream in(value);
    std::remove_reference_t<decltype(field)> parsed{};
    in >> parsed;
    if (in.fail() || !(in >> std::ws).eof()) return "evaluation." + key + ": cannot read '" + value + "'";
    field = parsed;
    return std::nullopt;
  };
  std::optional<std::string> error;
  if (key == "visible_min_cells") error = number(c.visible_min_cells);
  else if (key == "dynamic_speed_mps") error = number(c.dynamic_speed_mps);
  else if (key == "measurement_every") error = number(c.measurement_every);
  else if (key == "video_every") error = number(c.video_every);
  else if (key == "close_pair_m") error = number(c.close_pair_m);
  else return "evaluation." + key + ": unknown evaluation parameter";
  if (error) return error;
  if (c.visible_min_cells < 1) return std::string("evaluation.visible_min_cells: must be at least 1");
  if (!(c.dynamic_speed_mps >= 0)) return std::string("evaluation.dynamic_speed_mps: must not be negative");
  if (c.measurement_every < 0) return std::string("evaluation.measurement_every: must not be negative");
  if (c.video_every < 0) return std::string("evaluation.video_every: must not be negative");
  if (!(c.close_pair_m > 0)) return std::string("evaluation.close_pair_m: must be positive");
  return std::nullopt;
}

}  // namespace

StageConfigs make_stage_configs(const Scenario& scenario, std::uint64_t seed) {
  StageConfigs c;
  c.seed = seed;
  Scenario seeded = scenario;
  seeded.sumo_seed = static_cast<int>(seed);
  c.simulation = simulation_config(seeded);

  const CameraSpec& cam = scenario.camera;
  c.rig = to_camera_rig(cam);
  c.camera.width = cam.width;
  c.camera.height = cam.height;
  c.camera.focal_px = cam.focal_px;
  if (cam.cx >= 0) c.camera.cx = cam.cx;
  if (cam.cy >= 0) c.camera.cy = cam.cy;
  c.camera.baseline_m = cam.baseline_m;
  c.camera.height_m = cam.height_m;
  c.camera.pitch_deg = cam.pitch_deg;
  c.camera.max_range_m = cam.max_range_m;

  // The tracker's stereo uncertainty (eq. 15-17) is the camera's, unless the tracker block says otherwise.
  c.tracker.baseline_m = cam.baseline_m;
  c.tracker.focal_px = cam.focal_px;
  c.tracker.seed = seed;
  c.stereo.sensor = scenario.sensor == "ideal" ? stereo::Sensor::kIdeal : stereo::Sensor::kStereo;
  c.stereo.road_ransac_seed = static_cast<int>(seed % 2147483647);

  for (const auto& [key, value] : scenario.params) {
    const auto dot = key.find('.');
    const std::string block = key.substr(0, dot), field = dot == std::string::npos ? "" : key.substr(dot + 1);
    std::optional<std::string> error;
    if (block == "tracker") {
      error = grid::set_parameter(c.tracker, field, value);
    } else if (block == "stereo") {
      try {
        stereo::apply_setting(c.stereo, key, value);
      } catch (const std::exception& e) {
        error = e.what();
      }
    } else if (block == "reconstruction") {
      error = recon::apply_setting(c.reconstruction, key, value);
    } else if (block == "evaluation") {
      error = set_evaluation_parameter(c.evaluation, field, value);
    } else {
      error = key + ": unknown parameter block";
    }
    if (error) throw ScenarioError(scenario.dir.string() + ": " + *error);
  }
  if (auto error = grid::validate(c.tracker)) throw ScenarioError(*error);
  if (auto error = recon::validate(c.reconstruction)) throw ScenarioError("reconstruction." + *error);

  c.settings.emplace_back("scenario", scenario.name);
  c.settings.emplace_back("seed", text(seed));
  c.settings.emplace_back("frames", text(scenario.frames));
  c.settings.emplace_back("dt", text(scenario.dt));
  c.settings.emplace_back("sensor", stereo::to_string(c.stereo.sensor));
  c.settings.emplace_back("camera", text(cam.width) + "x" + text(cam.height) + ", f " + text(cam.focal_px) + " px, b " +
                                        text(cam.baseline_m) + " m, h " + text(cam.height_m) + " m, pitch " +
                                        text(cam.pitch_deg) + " deg");
  for (const auto& [key, value] : grid::list_parameters(c.tracker)) c.settings.emplace_back("tracker." + key, value);
  for (const auto& [key, value] : scenario.params)
    if (key.rfind("tracker.", 0) != 0) c.settings.emplace_back(key, value);
  for (const auto& [name, value] : scenario.parameters) c.settings.emplace_back("param." + name, value);
  return c;
}

Pipeline::Pipeline(const StageConfigs& configs)
    : configs_(configs),
      simulation_(configs.simulation),
      renderer_(configs.rig, to_render_world(simulation_.road())),
      front_end_(configs.camera, configs.stereo, configs.tracker.grid),
      tracker_(configs.tracker),
      no_motion_(configs.reconstruction) {
  no_motion_.use_motion = false;
}

Pipeline::~Pipeline() = default;

FrameOutput Pipeline::step() {
  FrameOutput out;
  auto t0 = Clock::now();
  frame_ = simulation_.next();
  out.timings.sim = ms_since(t0);

  t0 = Clock::now();
  renderer_.render_into(to_rig_pose(frame_.ego.rig), to_render_actors(frame_.actors), images_);
  out.timings.render = ms_since(t0);
  out.left = cv::Mat(images_.height, images_.width, CV_8UC1, images_.left.data());
  out.depth = cv::Mat(images_.height, images_.width, CV_32FC1, images_.depth.data());

  stereo::SensorImages sensor_images;
  sensor_images.left = out.left;
  sensor_images.right = cv::Mat(images_.height, images_.width, CV_8UC1, images_.right.data());
  sensor_images.depth = out.depth;
  sensor_ = front_end_.process(sensor_images, configs_.seed * 1000003ULL + static_cast<std::uint64_t>(index_));
  out.timings.stereo = sensor_.timings.disparity_ms + sensor_.timings.points_ms + sensor_.timings.road_ms;
  out.timings.measurement = sensor_.timings.elevation_ms + sensor_.timings.grid_ms;

  t0 = Clock::now();
  const grid::Odometry odometry{frame_.odometry.speed_mps, frame_.odometry.yaw_rate_rps, configs_.simulation.dt_s};
  const grid::CellEstimates& estimates = tracker_.step(sensor_.grid, odometry);
  out.timings.tracking = ms_since(t0);

  t0 = Clock::now();
  const auto augmented = recon::augment_points(sensor_.points.positions, estimates, configs_.reconstruction);
  objects_ = recon::reconstruct(augmented, configs_.reconstruction);
  out.timings.reconstruction = ms_since(t0);
  objects_no_motion_ = recon::reconstruct(augmented, no_motion_);  // the comparison run, not timed

  out.frame = &frame_;
  out.images = &images_;
  out.sensor = &sensor_;
  out.estimates = &estimates;
  out.objects = &objects_;
  out.objects_no_motion = &objects_no_motion_;
  out.particles = tracker_.particles().size();
  ++index_;
  return out;
}

}  // namespace pgt::eval
