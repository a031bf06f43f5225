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
#include "evaluation/cli/render_images.h"
#include "evaluation/scenario/sumocfg_defaults.h"
#include "evaluation/scenario/scenario_generator.h"
#include "evaluation/report/panels.h"
#include "evaluation/pipeline/pipeline.h"
#include "evaluation/scenario/scenario.h"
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
    "and the keys of the configuration's buildings and POIs as in pgt truth's scenery.csv; 0 = road,\n"
    "ground, sky; ids.tiff, 32-bit, instead when a key of the frame is above 65535).\n"
    "The camera faults (camera.* keys of camera_faults.h: noise, blur, vignetting, right-camera gain\n"
    "and rotation, body pitch) are applied as in `pgt run`.\n";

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
  // ego that leaves before says so); --ego auto's pre-pass covers a window around the frame only.
  if (scenario.bare_sumocfg && !scenario.frames_set && scenario.ego != "auto")
    scenario.frames = frame_index + 1, scenario.frames_set = true;
  resolve_sumocfg_defaults(
      scenario, scenario.sumo_seed, [](const std::string& text) { std::cerr << "pgt render: " << text << "\n"; },
      frame_index);
  GeneratedInputs generated(scenario);  // a generated scenario's SUMO inputs, while this runs
  scenario = generated.write(scenario);
  if (frame_index >= scenario.frames)
    throw std::runtime_error("--frame " + std::to_string(frame_index) + " is beyond the scenario's " +
                             std::to_string(scenario.frames) + " frames (0.." + std::to_string(scenario.frames - 1) + ")");

  // Simulate and render before touching the output directory: errors leave nothing behind.
  RenderImages images;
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
    images = to_render_images(rendered);
  }
  const fs::path out(o.out);
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec || !fs::is_directory(out)) throw std::runtime_error(out.string() + ": cannot create the output directory");
  write_render_images(out, images);
  if (images.ids_name != "ids.png")
    std::cerr << "pgt render: keys above 65535 in this frame: the id image is " << images.ids_name << " (32-bit)\n";
  return 0;
}

}  // namespace pgt::eval
