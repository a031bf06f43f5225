// Frame cost of the stereo renderer: both eyes plus depth and ids, town street with traffic.
// llvmpipe uses LP_NUM_THREADS rendering threads (default: the number of CPUs).
#include <benchmark/benchmark.h>

#include "render/stereo_renderer.h"
#include "tests/render/test_scenes.h"

namespace pgt::render {
namespace {

void BM_RenderStereoFrame(benchmark::State& state) {
  CameraRig rig;
  rig.width = static_cast<int>(state.range(0));
  rig.height = static_cast<int>(state.range(1));
  StereoRenderer renderer(rig, test::town_street());
  const std::vector<ActorBox> actors = test::town_traffic();
  double x = 0;
  StereoFrame frame;
  for (auto _ : state) {
    // The ego moves 0.5 m per frame so nothing is cached between frames.
    renderer.render_into(RigPose{x, -1.6, 0.0}, actors, frame);
    benchmark::DoNotOptimize(frame.depth.data());
    x = x < 5.0 ? x + 0.5 : 0.0;
  }
  state.SetLabel(renderer.context_description());
}
BENCHMARK(BM_RenderStereoFrame)->Args({640, 480})->Args({1280, 960})->Unit(benchmark::kMillisecond)->UseRealTime();

// The by-value API: a fresh StereoFrame (and its pages) every frame.
void BM_RenderStereoFrameByValue(benchmark::State& state) {
  StereoRenderer renderer(CameraRig{}, test::town_street());
  const std::vector<ActorBox> actors = test::town_traffic();
  for (auto _ : state) {
    StereoFrame frame = renderer.render(RigPose{0, -1.6, 0.0}, actors);
    benchmark::DoNotOptimize(frame.depth.data());
  }
}
BENCHMARK(BM_RenderStereoFrameByValue)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_RenderEmptyRoad(benchmark::State& state) {
  StereoRenderer renderer(CameraRig{}, test::straight_lane(12.0));
  for (auto _ : state) {
    StereoFrame frame = renderer.render(RigPose{}, {});
    benchmark::DoNotOptimize(frame.left.data());
  }
}
BENCHMARK(BM_RenderEmptyRoad)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace pgt::render

BENCHMARK_MAIN();
