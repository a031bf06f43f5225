// Frame cost of the stereo renderer on an OSM-derived network with its scenery: SUMO's
// game/A10KW (Debian's sumo-tools; 1967 lanes over 35 km, 18 buildings, 116 POIs), following
// vehicle veh3 through the shopping centre. Arg 0: road only, 1: road + scenery. Frames are
// the sim's own (poses and actors every 20 frames over 20 s), rendered in turn. Real time and the
// process's CPU time (llvmpipe renders on LP_NUM_THREADS threads of its own). Not run by ctest:
// `build/tests/evaluation/pipeline/pipeline_benchmarks`.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <vector>

#include "evaluation/pipeline/world_conversion.h"
#include "render/stereo_renderer.h"
#include "sim/simulation.h"

namespace pgt::eval {
namespace {

const std::filesystem::path kA10kw = "/usr/share/sumo/tools/game/A10KW.sumocfg";

struct Recorded {
  sim::RoadGeometry road;
  sim::Scenery scenery;
  std::vector<render::RigPose> poses;
  std::vector<std::vector<render::ActorBox>> actors;
};

const Recorded& recorded() {
  static const Recorded r = [] {
    Recorded out;
    sim::SimulationConfig config;
    config.sumocfg = kA10kw;
    config.ego_id = "veh3";
    sim::Simulation simulation(config);
    out.road = simulation.road();
    out.scenery = simulation.scenery();
    for (int k = 0; k < 400; ++k) {
      const sim::Frame f = simulation.next();
      if (k % 20) continue;
      out.poses.push_back(to_rig_pose(f.ego.rig));
      out.actors.push_back(to_render_actors(f.actors));
    }
    return out;
  }();
  return r;
}

void BM_RenderA10kw(benchmark::State& state) {
  if (!std::filesystem::exists(kA10kw)) {
    state.SkipWithError("no game/A10KW (sumo-tools)");
    return;
  }
  const Recorded& r = recorded();
  render::StereoRenderer renderer(render::CameraRig{},
                                  to_render_world(r.road, state.range(0) ? r.scenery : sim::Scenery{}));
  render::StereoFrame frame;
  std::size_t k = 0;
  for (auto _ : state) {
    renderer.render_into(r.poses[k], r.actors[k], frame);
    benchmark::DoNotOptimize(frame.depth.data());
    k = (k + 1) % r.poses.size();
  }
  state.SetLabel(state.range(0) ? "road + scenery" : "road only");
}
BENCHMARK(BM_RenderA10kw)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();

}  // namespace
}  // namespace pgt::eval

BENCHMARK_MAIN();
