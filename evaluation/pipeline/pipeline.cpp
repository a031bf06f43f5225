#include "evaluation/pipeline/pipeline.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <sstream>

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

// `key` as a whole word of `text` ("dt" is not in "width", "frames" not in "frames_set").
bool names_key(const std::string& text, const std::string& key) {
  const auto part = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.'; };
  for (auto at = text.find(key); at != std::string::npos; at = text.find(key, at + 1)) {
    const std::size_t end = at + key.size();
    if ((at == 0 || !part(text[at - 1])) && (end == text.size() || !part(text[end]) || (text[end] == '.' && end + 1 == text.size())))
      return true;
  }
  return false;
}

// A rule broken across fields names the key: the last setting of that key says where it came from;
// when the user did not set it, the last setting of another key the message names (rows + cols
// broken by a --set tracker.grid.cols names that --set).
[[noreturn]] void fail(const Scenario& scenario, const params::ParameterError& error) {
  if (const Setting* setting = scenario.setting_of(error.key)) throw ScenarioError(setting->error(error.message));
  for (auto it = scenario.settings.rbegin(); it != scenario.settings.rend(); ++it)
    if (names_key(error.message, it->key)) throw ScenarioError(it->error(error.text()));
  throw ScenarioError(error.text());
}

}  // namespace

StageConfigs make_stage_configs(const Scenario& scenario, std::uint64_t seed) {
  // Every setting is already in the scenario's configs (apply_override parsed and checked each
  // once). What the run derives goes into a copy, where no setting gave the key: the run's seed
  // drives the world (SUMO and its odometry noise, the road fit's RANSAC, the ideal sensor's
  // per-frame noise: all part of the sensor cache's key) and the tracker; tracker.seed moves the
  // tracker alone, so a run that changes it replays the recorded sensor frames. The tracker's
  // stereo uncertainty (eq. 15-17) is the camera's, unless the tracker block says otherwise.
  Scenario s = scenario;
  const auto given = [&](const char* key) { return scenario.setting_of(key) != nullptr; };
  s.sumo_seed = seed;
  if (!given("tracker.baseline_m")) s.tracker.baseline_m = s.camera.baseline_m;
  if (!given("tracker.focal_px")) s.tracker.focal_px = s.camera.focal_px;
  if (!given("tracker.seed")) s.tracker.seed = seed;
  if (!given("stereo.sensor")) s.stereo.sensor = s.sensor == "ideal" ? stereo::Sensor::kIdeal : stereo::Sensor::kStereo;
  if (!given("stereo.road_ransac_seed")) s.stereo.road_ransac_seed = static_cast<int>(seed % 2147483647);
  if (auto error = scenario_registry().check(s)) fail(scenario, *error);

  StageConfigs c;
  c.seed = seed;
  c.simulation = simulation_config(s);
  c.camera = s.camera;
  c.rig = to_camera_rig(s.camera);
  c.faults = s.faults;
  c.rig.right_rotation = s.faults.right_rotation;
  c.tracker = s.tracker;
  c.stereo = s.stereo;
  c.reconstruction = s.reconstruction;
  c.objects = s.objects;
  c.evaluation = s.evaluation;
  // The object layer sees what the stereo front end sees: the left camera's wedge less the first
  // num_disparities columns (SGBM gives no depth there), out to the polar grid's range.
  c.view.baseline_m = c.camera.baseline_m;
  c.view.focal_px = c.camera.focal_px;
  const int first_column = c.stereo.sensor == stereo::Sensor::kStereo ? c.stereo.num_disparities : 0;
  c.view.tan_left = (first_column - c.camera.principal_u()) / c.camera.focal_px;
  c.view.tan_right = (c.camera.width - 1 - c.camera.principal_u()) / c.camera.focal_px;
  c.view.tan_image_left = -c.camera.principal_u() / c.camera.focal_px;
  c.view.max_range_m = c.reconstruction.polar_max_range_m;

  c.settings = {{"scenario", scenario.name},
                {"seed", text(seed)},
                {"frames", text(scenario.frames)},
                {"dt", text(scenario.dt)},
                {"sensor", stereo::to_string(c.stereo.sensor)}};
  for (auto& entry : scenario_registry().values(s)) c.settings.push_back(std::move(entry));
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
      tracker_rng_(configs.tracker.seed),
      tracker_(configs.tracker, tracker_rng_),
      no_motion_(configs.reconstruction),
      object_tracker_(configs.objects, configs.view) {
  no_motion_.use_motion = false;
}

Pipeline::~Pipeline() = default;

std::optional<FrameOutput> Pipeline::step() {
  const SensorFrame* next = sensors_->next();
  if (!next) return std::nullopt;
  const SensorFrame& s = *next;
  StageTimings timings = s.timings;

  auto t0 = Clock::now();
  const grid::Odometry odometry{s.frame.odometry.speed_mps, s.frame.odometry.yaw_rate_rps, configs_.simulation.dt_s};
  const grid::CellEstimates& estimates = tracker_.step(s.sensor.grid, odometry);
  timings.tracking = ms_since(t0);

  t0 = Clock::now();
  const auto augmented = recon::augment_points(s.sensor.points.positions, estimates, configs_.reconstruction);
  objects_ = recon::reconstruct(augmented, configs_.reconstruction);
  timings.reconstruction = ms_since(t0);

  if (configs_.objects.enabled) {
    t0 = Clock::now();
    tracks_ = object_tracker_.step(objects::clusters_from_reconstruction(augmented, objects_, configs_.objects.cell_m), odometry);
    if (configs_.objects.grid_feedback > 0) tracker_.steer(object_tracker_.velocity_hints(), configs_.objects.grid_feedback);
    timings.objects = ms_since(t0);
  }
  objects_no_motion_ = recon::reconstruct(augmented, no_motion_);  // the comparison run, not timed

  cv::Mat left;
  if (!s.images.left.empty())
    left = cv::Mat(s.images.height, s.images.width, CV_8UC1, const_cast<std::uint8_t*>(s.images.left.data()));
  const cv::Mat depth(s.images.height, s.images.width, CV_32FC1, const_cast<float*>(s.images.depth.data()));
  return FrameOutput{s.frame,  s.images, s.sensor, estimates, objects_, objects_no_motion_, tracks_,
                     left,     depth,    timings,  tracker_.particles().size()};
}

}  // namespace pgt::eval
