#pragma once
// The bench's pipeline for one scenario: SUMO -> render -> stereo (or ideal) -> tracker ->
// reconstruction -> object tracks, one frame per step, each stage timed. Plain data passes between stages; the
// stages themselves know nothing of each other.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "evaluation/scenario/parameters.h"
#include "evaluation/scenario/scenario.h"
#include "render/stereo_renderer.h"
#include "sim/simulation.h"
#include "tracker/grid/particle_grid.h"
#include "tracker/objects/object_tracker.h"
#include "tracker/reconstruction/reconstruction.h"
#include "tracker/reconstruction/reconstruction_config.h"
#include "tracker/stereo/front_end.h"

namespace pgt::eval {

struct StageConfigs {
  sim::SimulationConfig simulation;
  render::CameraRig rig;          // the rendered cameras: the scenario's camera and its right-camera rotation fault
  CameraFaults faults;            // image faults and body pitch (camera_faults.h); all off by default
  stereo::StereoCamera camera;
  stereo::StereoConfig stereo;
  grid::TrackerConfig tracker;
  recon::ReconstructionConfig reconstruction;
  objects::ObjectConfig objects;
  objects::SensorView view;     // the object layer's view of the sensor, from the camera and stereo
  EvaluationConfig evaluation;
  std::uint64_t seed = 1;  // the world's (SUMO, road fit, sensor noise) and, unless tracker.seed, the tracker's
  std::vector<std::pair<std::string, std::string>> settings;  // every parameter, for reports
};

// Builds every stage's configuration from the scenario (camera, odometry, then the tracker.*,
// stereo.*, reconstruction.* and evaluation.* settings in order) with one seed for all generators.
// Throws ScenarioError naming the key, and the file and line or flag that set it, on unknown keys
// or invalid values.
StageConfigs make_stage_configs(const Scenario& scenario, std::uint64_t seed);

// Wall time of each stage of one frame, ms.
struct StageTimings {
  double sim = 0, render = 0, stereo = 0, measurement = 0, tracking = 0, reconstruction = 0, objects = 0;
  double total() const { return sim + render + stereo + measurement + tracking + reconstruction + objects; }
};

// What the stages before the tracker give one frame: the truth, the images and the sensor's
// result. This is what the sensor cache records and replays (sensor_cache.h); a replayed frame
// holds what the later stages read: images.left (when asked for), depth and ids, not right;
// sensor.sensor, grid, points and disparity, not road or elevation.
struct SensorFrame {
  sim::Frame frame;
  render::StereoFrame images;
  stereo::FrameResult sensor;
  StageTimings timings;  // sim, render, stereo, measurement (replayed: as recorded)
};

// Where the pipeline's sensor frames come from: the live stages, or a recording.
class SensorSource {
 public:
  virtual ~SensorSource() = default;
  // Frame k on the k-th call, valid until the next call; nullptr once the world has ended for the
  // ego (sim::Simulation::try_next).
  virtual const SensorFrame* next() = 0;
  // What happened to the ego so far (sim::Simulation::events()): the events of the frames
  // delivered, and the end once next() returned nullptr.
  virtual std::vector<sim::WorldEvent> events() const = 0;
};

// SUMO, the GL context and the stereo front end (throws on failure to start them).
std::unique_ptr<SensorSource> live_sensors(const StageConfigs& configs);

// The seed of the ideal sensor's disparity noise, and of the image faults' noise (which draws its
// own stream from it, render/sensor_faults.h), in frame `index` of a run seeded `seed`.
std::uint64_t sensor_noise_seed(std::uint64_t seed, int index);

// The ego's longitudinal acceleration between two frames dt_s apart, from their speeds, m/s^2:
// what drives the body's pitch (sim/vehicle_pitch.h).
double longitudinal_acceleration(double previous_speed_mps, double speed_mps, double dt_s);

// One frame through every stage: every stage's result, by reference (each always there; valid
// until the next step), so no reader checks for a missing one.
struct FrameOutput {
  const sim::Frame& frame;
  const render::StereoFrame& images;
  const stereo::FrameResult& sensor;
  const grid::CellEstimates& estimates;
  const recon::ReconstructionResult& objects;            // labelling with motion
  const recon::ReconstructionResult& objects_no_motion;  // vicinity alone (Fig. 13)
  const std::vector<objects::Track>& tracks;             // the object layer's live tracks (none when objects.enabled is false)
  cv::Mat left, depth;  // views of images.left (empty when not replayed) and images.depth
  StageTimings timings;
  std::size_t particles = 0;
};

class Pipeline {
 public:
  explicit Pipeline(const StageConfigs& configs);  // live sensors: starts SUMO and the GL context
  Pipeline(const StageConfigs& configs, std::unique_ptr<SensorSource> sensors);
  ~Pipeline();
  Pipeline(const Pipeline&) = delete;
  Pipeline& operator=(const Pipeline&) = delete;

  // The next frame through every stage; nullopt once the world has ended (events() says why).
  std::optional<FrameOutput> step();
  std::vector<sim::WorldEvent> events() const { return sensors_->events(); }
  const StageConfigs& configs() const { return configs_; }

 private:
  StageConfigs configs_;
  std::unique_ptr<SensorSource> sensors_;
  grid::Rng tracker_rng_;  // the tracker's generator, seeded with tracker.seed (before tracker_, which draws from it)
  grid::ParticleGrid tracker_;
  recon::ReconstructionConfig no_motion_;
  recon::ReconstructionResult objects_, objects_no_motion_;
  objects::ObjectTracker object_tracker_;
  std::vector<objects::Track> tracks_;  // empty when objects.enabled is false
};

}  // namespace pgt::eval
