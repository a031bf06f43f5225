#pragma once
// The bench's pipeline for one scenario: SUMO -> render -> stereo (or ideal) -> tracker ->
// reconstruction, one frame per step, each stage timed. Plain data passes between stages; the
// stages themselves know nothing of each other.
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "evaluation/pipeline/parameters.h"
#include "evaluation/pipeline/scenario.h"
#include "render/stereo_renderer.h"
#include "sim/simulation.h"
#include "tracker/grid/particle_grid.h"
#include "tracker/reconstruction/reconstruction.h"
#include "tracker/reconstruction/reconstruction_config.h"
#include "tracker/stereo/front_end.h"

namespace pgt::eval {

struct StageConfigs {
  sim::SimulationConfig simulation;
  render::CameraRig rig;
  stereo::StereoCamera camera;
  stereo::StereoConfig stereo;
  grid::TrackerConfig tracker;
  recon::ReconstructionConfig reconstruction;
  EvaluationConfig evaluation;
  std::uint64_t seed = 1;
  std::vector<std::pair<std::string, std::string>> settings;  // every parameter, for reports
};

// Builds every stage's configuration from the scenario (camera, odometry, then the tracker.*,
// stereo.*, reconstruction.* and evaluation.* settings in order) with one seed for all generators.
// Throws ScenarioError naming the key, and the file and line or flag that set it, on unknown keys
// or invalid values.
StageConfigs make_stage_configs(const Scenario& scenario, std::uint64_t seed);

// Wall time of each stage of one frame, ms.
struct StageTimings {
  double sim = 0, render = 0, stereo = 0, measurement = 0, tracking = 0, reconstruction = 0;
  double total() const { return sim + render + stereo + measurement + tracking + reconstruction; }
};

// One frame through every stage; references stay valid until the next step.
struct FrameOutput {
  const sim::Frame* frame = nullptr;
  const render::StereoFrame* images = nullptr;
  const stereo::FrameResult* sensor = nullptr;
  const grid::CellEstimates* estimates = nullptr;
  const recon::ReconstructionResult* objects = nullptr;             // labelling with motion
  const recon::ReconstructionResult* objects_no_motion = nullptr;   // vicinity alone (Fig. 13)
  cv::Mat left, depth;  // views of images->left and images->depth
  StageTimings timings;
  std::size_t particles = 0;
};

class Pipeline {
 public:
  Pipeline(const StageConfigs& configs);  // starts SUMO and the GL context; throws on failure
  ~Pipeline();
  Pipeline(const Pipeline&) = delete;
  Pipeline& operator=(const Pipeline&) = delete;

  FrameOutput step();
  const StageConfigs& configs() const { return configs_; }
  stereo::StereoFrontEnd& front_end() { return front_end_; }

 private:
  StageConfigs configs_;
  sim::Simulation simulation_;
  render::StereoRenderer renderer_;
  stereo::StereoFrontEnd front_end_;
  grid::ParticleGrid tracker_;
  recon::ReconstructionConfig no_motion_;
  sim::Frame frame_;
  render::StereoFrame images_;
  stereo::FrameResult sensor_;
  recon::ReconstructionResult objects_, objects_no_motion_;
  int index_ = 0;
};

}  // namespace pgt::eval
