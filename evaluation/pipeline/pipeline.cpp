#include "evaluation/pipeline/pipeline.h"

#include <algorithm>
#include <chrono>
#include <sstream>

#include "evaluation/pipeline/input_limits.h"
#include "evaluation/pipeline/work_limits.h"
#include "evaluation/pipeline/world_conversion.h"
#include "tracker/objects/clusters.h"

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

// A rule broken across fields names the key: the last setting of that key says where it came from;
// when the user did not set it, the last setting of another key the message names (rows + cols
// broken by a --set tracker.grid.cols names that --set).
[[noreturn]] void fail(const Scenario& scenario, const params::ParameterError& error) {
  for (auto it = scenario.settings.rbegin(); it != scenario.settings.rend(); ++it)
    if (it->key == error.key) throw ScenarioError(it->error(error.message));
  for (auto it = scenario.settings.rbegin(); it != scenario.settings.rend(); ++it)
    if (error.message.find(it->key) != std::string::npos) throw ScenarioError(it->error(error.text()));
  throw ScenarioError(error.text());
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
  seeded.sumo_seed = seed;
  c.simulation = simulation_config(seeded);

  c.camera = scenario.camera;
  c.rig = to_camera_rig(scenario.camera);
  c.faults = scenario.faults;
  c.rig.right_rotation = scenario.faults.right_rotation;
  // The tracker's stereo uncertainty (eq. 15-17) is the camera's, unless the tracker block says otherwise.
  c.tracker.baseline_m = scenario.camera.baseline_m;
  c.tracker.focal_px = scenario.camera.focal_px;
  c.tracker.seed = seed;
  c.stereo.sensor = scenario.sensor == "ideal" ? stereo::Sensor::kIdeal : stereo::Sensor::kStereo;
  c.stereo.road_ransac_seed = static_cast<int>(seed % 2147483647);

  const StageParameters stages{c.tracker, c.stereo, c.reconstruction, c.objects, c.evaluation};
  for (const Setting& setting : scenario.settings)
    if (auto error = set_stage_parameter(stages, setting.key, setting.value)) throw ScenarioError(setting.error(error->message));
  if (auto error = stereo::validate(c.camera)) fail(scenario, *error);
  if (auto error = camera_fault_parameters().check(c.faults)) fail(scenario, *error);
  if (auto error = validate(stages)) fail(scenario, *error);
  if (auto beyond = frames_beyond_limit(scenario.frames)) throw ScenarioError("frames: " + *beyond);
  if (auto error = work_beyond_limits(c.camera, c.stereo, c.tracker)) fail(scenario, *error);
  // Across stages: SGBM searches num_disparities columns to the left of each pixel, so the image
  // must be wider (OpenCV aborts otherwise). Named by whichever key the user set.
  if (c.stereo.sensor == stereo::Sensor::kStereo && c.stereo.num_disparities >= c.camera.width) {
    const bool disparities_set = std::any_of(scenario.settings.begin(), scenario.settings.end(),
                                             [](const Setting& s) { return s.key == "stereo.num_disparities"; });
    const std::string disparities = std::to_string(c.stereo.num_disparities), width = std::to_string(c.camera.width);
    if (disparities_set)
      fail(scenario, {"stereo.num_disparities", disparities + " must be below camera.width (" + width + ")"});
    throw ScenarioError("camera.width: " + width + " must be above stereo.num_disparities (" + disparities + ")");
  }
  if (auto error = input_beyond_limits(scenario, c.camera, c.stereo, c.tracker)) fail(scenario, *error);
  // The object layer sees what the stereo front end sees: the left camera's wedge less the first
  // num_disparities columns (SGBM gives no depth there), out to the polar grid's range.
  c.view.baseline_m = c.camera.baseline_m;
  c.view.focal_px = c.camera.focal_px;
  const int first_column = c.stereo.sensor == stereo::Sensor::kStereo ? c.stereo.num_disparities : 0;
  c.view.tan_left = (first_column - c.camera.principal_u()) / c.camera.focal_px;
  c.view.tan_right = (c.camera.width - 1 - c.camera.principal_u()) / c.camera.focal_px;
  c.view.tan_image_left = -c.camera.principal_u() / c.camera.focal_px;
  c.view.max_range_m = c.reconstruction.polar_max_range_m;

  c.settings.emplace_back("scenario", scenario.name);
  c.settings.emplace_back("seed", text(seed));
  c.settings.emplace_back("frames", text(scenario.frames));
  c.settings.emplace_back("dt", text(scenario.dt));
  c.settings.emplace_back("sensor", stereo::to_string(c.stereo.sensor));
  list(c.settings, stereo::camera_parameters(), c.camera);
  list(c.settings, camera_fault_parameters(), c.faults);
  list(c.settings, grid::tracker_parameters(), c.tracker);
  list(c.settings, stereo::stereo_parameters(), c.stereo);
  list(c.settings, recon::reconstruction_parameters(), c.reconstruction);
  list(c.settings, objects::object_parameters(), c.objects);
  list(c.settings, evaluation_parameters(), c.evaluation);
  for (const auto& [name, value] : scenario.parameters) c.settings.emplace_back("param." + name, value);
  return c;
}

namespace {

// The stages before the tracker, run live: SUMO -> render -> stereo (or ideal) front end.
class LiveSensors : public SensorSource {
 public:
  explicit LiveSensors(const StageConfigs& configs)
      : seed_(configs.seed),
        dt_s_(configs.simulation.dt_s),
        image_faults_(configs.faults.image),
        simulation_(configs.simulation),
        renderer_(configs.rig, to_render_world(simulation_.road(), simulation_.scenery())),
        body_pitch_(configs.faults.body_pitch),
        front_end_(configs.camera, configs.stereo, configs.tracker.grid) {}

  const SensorFrame* next() override {
    SensorFrame& s = current_;
    auto t0 = Clock::now();
    std::optional<sim::Frame> frame = simulation_.try_next();
    if (!frame) return nullptr;
    s.frame = std::move(*frame);
    s.timings.sim = ms_since(t0);

    // The body pitches with the ego's acceleration since the last frame (none before the first).
    const double acceleration =
        index_ == 0 ? 0.0 : longitudinal_acceleration(previous_speed_mps_, s.frame.ego.speed_mps, dt_s_);
    const double pitch_deg = index_ == 0 ? 0.0 : body_pitch_.step(acceleration, dt_s_);
    previous_speed_mps_ = s.frame.ego.speed_mps;

    t0 = Clock::now();
    render::RigPose pose = to_rig_pose(s.frame.ego.rig);
    pose.pitch_deg = pitch_deg;
    renderer_.render_into(pose, to_render_actors(s.frame.actors), s.images);
    render::apply_image_faults(image_faults_, renderer_.rig(), sensor_noise_seed(seed_, index_), s.images);
    s.timings.render = ms_since(t0);

    stereo::SensorImages sensor_images;
    sensor_images.left = cv::Mat(s.images.height, s.images.width, CV_8UC1, s.images.left.data());
    sensor_images.right = cv::Mat(s.images.height, s.images.width, CV_8UC1, s.images.right.data());
    sensor_images.depth = cv::Mat(s.images.height, s.images.width, CV_32FC1, s.images.depth.data());
    s.sensor = front_end_.process(sensor_images, sensor_noise_seed(seed_, index_));
    s.timings.stereo = s.sensor.timings.disparity_ms + s.sensor.timings.points_ms + s.sensor.timings.road_ms;
    s.timings.measurement = s.sensor.timings.elevation_ms + s.sensor.timings.grid_ms;
    ++index_;
    return &s;
  }

  std::vector<sim::WorldEvent> events() const override { return simulation_.events(); }

 private:
  std::uint64_t seed_;
  double dt_s_;
  render::ImageFaults image_faults_;
  sim::Simulation simulation_;
  render::StereoRenderer renderer_;
  sim::PitchModel body_pitch_;
  double previous_speed_mps_ = 0;
  stereo::StereoFrontEnd front_end_;
  SensorFrame current_;
  int index_ = 0;
};

}  // namespace

std::unique_ptr<SensorSource> live_sensors(const StageConfigs& configs) { return std::make_unique<LiveSensors>(configs); }

std::uint64_t sensor_noise_seed(std::uint64_t seed, int index) {
  return seed * 1000003ULL + static_cast<std::uint64_t>(index);
}

double longitudinal_acceleration(double previous_speed_mps, double speed_mps, double dt_s) {
  return (speed_mps - previous_speed_mps) / dt_s;
}

Pipeline::Pipeline(const StageConfigs& configs) : Pipeline(configs, live_sensors(configs)) {}

Pipeline::Pipeline(const StageConfigs& configs, std::unique_ptr<SensorSource> sensors)
    : configs_(configs),
      sensors_(std::move(sensors)),
      tracker_(configs.tracker),
      no_motion_(configs.reconstruction),
      object_tracker_(configs.objects, configs.view) {
  no_motion_.use_motion = false;
}

Pipeline::~Pipeline() = default;

std::optional<FrameOutput> Pipeline::step() {
  const SensorFrame* next = sensors_->next();
  if (!next) return std::nullopt;
  const SensorFrame& s = *next;
  FrameOutput out;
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

  if (configs_.objects.enabled) {
    t0 = Clock::now();
    tracks_ = object_tracker_.step(objects::clusters_from_reconstruction(augmented, objects_, configs_.objects.cell_m), odometry);
    out.timings.objects = ms_since(t0);
  }
  objects_no_motion_ = recon::reconstruct(augmented, no_motion_);  // the comparison run, not timed

  out.frame = &s.frame;
  out.images = &s.images;
  out.sensor = &s.sensor;
  out.estimates = &estimates;
  out.objects = &objects_;
  out.objects_no_motion = &objects_no_motion_;
  out.tracks = &tracks_;
  out.particles = tracker_.particles().size();
  return out;
}

}  // namespace pgt::eval
