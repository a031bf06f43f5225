// pgt render: one frame of a scenario as the camera sees it (simulation and renderer only,
// no tracker), so a user can check what a scenario looks like before running the pipeline.
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "evaluation/cli/arguments.h"
#include "evaluation/cli/commands.h"
#include "evaluation/pipeline/sumocfg_defaults.h"
#include "evaluation/pipeline/scenario_generator.h"
#include "evaluation/report/panels.h"
#include "evaluation/pipeline/pipeline.h"
#include "evaluation/pipeline/scenario.h"
#include "evaluation/pipeline/world_conversion.h"
#include "render/sensor_faults.h"
#include "render/stereo_renderer.h"
#include "sim/simulation.h"

namespace pgt::eval {
namespace fs = std::filesystem;

const char* const kRenderUsage =
    "usage: pgt render (SCENARIO_DIR | --sumocfg FILE [--ego ID]) --frame N [--seed S]\n"
    "                  [--frames N] [--params FILE]... [--set KEY=VALUE]... --out DIR\n"
    "Simulates the scenario up to frame N (0 = the first frame) and writes what the stereo rig\n"
    "sees then into DIR: left.png and right.png (8-bit grey), depth.tiff (32-bit float, metres\n"
    "along the left optical axis, inf where sky) and ids.png (16-bit actor keys as in truth.csv,\n"
    "and the keys of the configuration's buildings and POIs, docs/scenery.md; 0 = road, ground, sky).\n"
    "The camera faults (camera.* keys of camera_faults.h: noise, blur, vignetting, right-camera gain\n"
    "and rotation, body pitch) are applied as in `pgt run`.\n";

namespace {

// The four images of one rendered frame, as OpenCV writes them.
struct Images {
  cv::Mat left, right, depth, ids;
};

Images to_images(const render::StereoFrame& f) {
  Images im;
  const int w = f.width, h = f.height;
  im.left = cv::Mat(h, w, CV_8UC1, const_cast<std::uint8_t*>(f.left.data())).clone();
  im.right = cv::Mat(h, w, CV_8UC1, const_cast<std::uint8_t*>(f.right.data())).clone();
  im.depth = cv::Mat(h, w, CV_32FC1, const_cast<float*>(f.depth.data())).clone();
  im.ids = cv::Mat(h, w, CV_16UC1);
  for (int v = 0; v < h; ++v) {
    auto* row = im.ids.ptr<std::uint16_t>(v);
    for (int u = 0; u < w; ++u) {
      const std::uint32_t id = f.ids[static_cast<std::size_t>(v) * w + u];
      if (id > 0xFFFFu) throw std::runtime_error("actor key " + std::to_string(id) + " does not fit a 16-bit ids.png");
      row[u] = static_cast<std::uint16_t>(id);
    }
  }
  return im;
}

// Writes every image under a hidden temporary name (with the final extension, which picks
// the codec), then renames them all: a failure leaves no file that looks complete.
void write_images(const fs::path& out, const Images& im) {
  const std::pair<const char*, const cv::Mat*> files[] = {
      {"left.png", &im.left}, {"right.png", &im.right}, {"depth.tiff", &im.depth}, {"ids.png", &im.ids}};
  std::vector<std::pair<fs::path, fs::path>> written;  // (temporary, final)
  auto cleanup = [&] {
    std::error_code ignored;
    for (const auto& [tmp, final_path] : written) fs::remove(tmp, ignored);
  };
  try {
    for (const auto& [name, image] : files) {
      const fs::path final_path = out / name;
      const fs::path tmp = out / (std::string(".tmp-") + name);
      written.emplace_back(tmp, final_path);
      write_image(tmp, *image);
    }
    for (const auto& [tmp, final_path] : written) fs::rename(tmp, final_path);
  } catch (...) {
    cleanup();
    throw;
  }
}

}  // namespace

int render_command(const std::vector<std::string>& args) {
  for (const auto& a : args) {
    if (a == "--help" || a == "-h") {
      std::cout << kRenderUsage;
      return 0;
    }
  }
  const CommandLine o = parse_command_line(args, {"--frame"}, true);
  if (!o.extra.count("--frame")) throw UsageError("--frame N is required");
  const int frame_index = parse_int("--frame", o.extra.at("--frame"), 0);
  Scenario scenario = o.scenario();
  for (const auto& setting : o.overrides()) apply_override(scenario, setting);
  if (o.frames) scenario.frames = *o.frames, scenario.frames_set = true;
  if (o.seed) scenario.sumo_seed = *o.seed;
  // One frame needs no run to the configuration's end: with an ego given, frames stop at it (an
  // ego that leaves before says so); --ego auto still takes its bounded pre-pass.
  if (scenario.bare_sumocfg && !scenario.frames_set && scenario.ego != "auto")
    scenario.frames = frame_index + 1, scenario.frames_set = true;
  resolve_sumocfg_defaults(scenario, scenario.sumo_seed,
                           [](const std::string& text) { std::cerr << "pgt render: " << text << "\n"; });
  const GeneratedInputs generated(scenario);  // a generated scenario's SUMO inputs, while this runs
  if (frame_index >= scenario.frames)
    throw std::runtime_error("--frame " + std::to_string(frame_index) + " is beyond the scenario's " +
                             std::to_string(scenario.frames) + " frames (0.." + std::to_string(scenario.frames - 1) + ")");

  // Simulate and render before touching the output directory: errors leave nothing behind.
  Images images;
  {
    // The camera faults as the pipeline applies them (pipeline.cpp): the body pitch from the ego's
    // acceleration over the frames so far, the right camera's rotation, the image faults with
    // that frame's noise seed.
    const StageConfigs configs = make_stage_configs(scenario, scenario.sumo_seed);
    sim::Simulation simulation(configs.simulation);
    sim::PitchModel body_pitch(configs.faults.body_pitch);
    sim::Frame frame;
    double previous_speed_mps = 0, pitch_deg = 0;
    for (int i = 0; i <= frame_index; ++i) {
      frame = simulation.next();
      if (i > 0)
        pitch_deg = body_pitch.step(longitudinal_acceleration(previous_speed_mps, frame.ego.speed_mps, scenario.dt), scenario.dt);
      previous_speed_mps = frame.ego.speed_mps;
    }
    render::StereoRenderer renderer(configs.rig, to_render_world(simulation.road(), simulation.scenery()));
    render::RigPose pose = to_rig_pose(frame.ego.rig);
    pose.pitch_deg = pitch_deg;
    render::StereoFrame rendered = renderer.render(pose, to_render_actors(frame.actors));
    render::apply_image_faults(configs.faults.image, configs.rig, sensor_noise_seed(configs.seed, frame_index), rendered);
    images = to_images(rendered);
  }
  const fs::path out(o.out);
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec || !fs::is_directory(out)) throw std::runtime_error(out.string() + ": cannot create the output directory");
  write_images(out, images);
  return 0;
}

}  // namespace pgt::eval
