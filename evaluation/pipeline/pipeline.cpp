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

template <class Config>
void list(std::vector<std::pair<std::string, std::string>>& out, const params::ParameterTable<Config>& table,
          const Config& config) {
  for (auto& entry : table.values(config)) out.push_back(std::move(entry));
}

// A rule broken across fields names the key: the last setting of that key says where it came from.
[[noreturn]] void fail(const Scenario& scenario, const params::ParameterError& error) {
  for (auto it = scenario.settings.rbegin(); it != scenario.settings.rend(); ++it)
    if (it->key == error.key) throw ScenarioError(it->error(error.message));
  throw ScenarioError(error.text());
}

}  // namespace

StageConfigs make_stage_configs(const Scenario& scenario, std::uint64_t seed) {
  StageConfigs c;
  c.seed = seed;
  Scenario seeded = scenario;
  seeded.sumo_seed = seed;
  c.simulation = simulation_config(seeded);

  c.camera = scenario.camera;
  c.rig = to_camera_rig(scenario.camera);
  // The tracker's stereo uncertainty (eq. 15-17) is the camera's, unless the tracker block says otherwise.
  c.tracker.baseline_m = scenario.camera.baseline_m;
  c.tracker.focal_px = scenario.camera.focal_px;
  c.tracker.seed = seed;
  c.stereo.sensor = scenario.sensor == "ideal" ? stereo::Sensor::kIdeal : stereo::Sensor::kStereo;
  c.stereo.road_ransac_seed = static_cast<int>(seed % 2147483647);

  const StageParameters stages{c.tracker, c.stereo, c.reconstruction, c.evaluation};
  for (const Setting& setting : scenario.settings)
    if (auto error = set_stage_parameter(stages, setting.key, setting.value)) throw ScenarioError(setting.error(error->message));
  if (auto error = stereo::validate(c.camera)) fail(scenario, *error);
  if (auto error = validate(stages)) fail(scenario, *error);

  c.settings.emplace_back("scenario", scenario.name);
  c.settings.emplace_back("seed", text(seed));
  c.settings.emplace_back("frames", text(scenario.frames));
  c.settings.emplace_back("dt", text(scenario.dt));
  c.settings.emplace_back("sensor", stereo::to_string(c.stereo.sensor));
  list(c.settings, stereo::camera_parameters(), c.camera);
  list(c.settings, grid::tracker_parameters(), c.tracker);
  list(c.settings, stereo::stereo_parameters(), c.stereo);
  list(c.settings, recon::reconstruction_parameters(), c.reconstruction);
  list(c.settings, evaluation_parameters(), c.evaluation);
  for (const Setting& p : scenario.parameters) c.settings.emplace_back(p.key, p.value);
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
