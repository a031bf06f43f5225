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
  // The run's seed drives the world (SUMO and its odometry noise, the road fit's RANSAC, the ideal
  // sensor's per-frame noise: all part of the sensor cache's key) and the tracker. tracker.seed
  // (applied below with the other tracker.* keys) moves the tracker alone, so a run that changes it
  // replays the recorded sensor frames.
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

namespace {

// The stages before the tracker, run live: SUMO -> render -> stereo (or ideal) front end.
class LiveSensors : public SensorSource {
 public:
  explicit LiveSensors(const StageConfigs& configs)
      : seed_(configs.seed),
        simulation_(configs.simulation),
        renderer_(configs.rig, to_render_world(simulation_.road())),
        front_end_(configs.camera, configs.stereo, configs.tracker.grid) {}

  const SensorFrame& next() override {
    SensorFrame& s = current_;
    auto t0 = Clock::now();
    s.frame = simulation_.next();
    s.timings.sim = ms_since(t0);

    t0 = Clock::now();
    renderer_.render_into(to_rig_pose(s.frame.ego.rig), to_render_actors(s.frame.actors), s.images);
    s.timings.render = ms_since(t0);

    stereo::SensorImages sensor_images;
    sensor_images.left = cv::Mat(s.images.height, s.images.width, CV_8UC1, s.images.left.data());
    sensor_images.right = cv::Mat(s.images.height, s.images.width, CV_8UC1, s.images.right.data());
    sensor_images.depth = cv::Mat(s.images.height, s.images.width, CV_32FC1, s.images.depth.data());
    s.sensor = front_end_.process(sensor_images, sensor_noise_seed(seed_, index_));
    s.timings.stereo = s.sensor.timings.disparity_ms + s.sensor.timings.points_ms + s.sensor.timings.road_ms;
    s.timings.measurement = s.sensor.timings.elevation_ms + s.sensor.timings.grid_ms;
    ++index_;
    return s;
  }

 private:
  std::uint64_t seed_;
  sim::Simulation simulation_;
  render::StereoRenderer renderer_;
  stereo::StereoFrontEnd front_end_;
  SensorFrame current_;
  int index_ = 0;
};

}  // namespace

std::unique_ptr<SensorSource> live_sensors(const StageConfigs& configs) { return std::make_unique<LiveSensors>(configs); }

std::uint64_t sensor_noise_seed(std::uint64_t seed, int index) {
  return seed * 1000003ULL + static_cast<std::uint64_t>(index);
}

Pipeline::Pipeline(const StageConfigs& configs) : Pipeline(configs, live_sensors(configs)) {}

Pipeline::Pipeline(const StageConfigs& configs, std::unique_ptr<SensorSource> sensors)
    : configs_(configs), sensors_(std::move(sensors)), tracker_(configs.tracker), no_motion_(configs.reconstruction) {
  no_motion_.use_motion = false;
}

Pipeline::~Pipeline() = default;

FrameOutput Pipeline::step() {
  FrameOutput out;
  const SensorFrame& s = sensors_->next();
  out.timings = s.timings;
  if (!s.images.left.empty())
    out.left = cv::Mat(s.images.height, s.images.width, CV_8UC1, const_cast<std::uint8_t*>(s.images.left.data()));
  out.depth = cv::Mat(s.images.height, s.images.width, CV_32FC1, const_cast<float*>(s.images.depth.data()));

  auto t0 = Clock::now();
  const grid::Odometry odometry{s.frame.odometry.speed_mps, s.frame.odometry.yaw_rate_rps, configs_.simulation.dt_s};
  const grid::CellEstimates& estimates = tracker_.step(s.sensor.grid, odometry);
  out.timings.tracking = ms_since(t0);

  t0 = Clock::now();
  const auto augmented = recon::augment_points(s.sensor.points.positions, estimates, configs_.reconstruction);
  objects_ = recon::reconstruct(augmented, configs_.reconstruction);
  out.timings.reconstruction = ms_since(t0);
  objects_no_motion_ = recon::reconstruct(augmented, no_motion_);  // the comparison run, not timed

  out.frame = &s.frame;
  out.images = &s.images;
  out.sensor = &s.sensor;
  out.estimates = &estimates;
  out.objects = &objects_;
  out.objects_no_motion = &objects_no_motion_;
  out.particles = tracker_.particles().size();
  return out;
}

}  // namespace pgt::eval
