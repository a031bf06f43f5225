// Frame cost of the stereo renderer: both eyes plus depth and ids, town street with traffic.
// llvmpipe uses LP_NUM_THREADS rendering threads (default: the number of CPUs).
#include <benchmark/benchmark.h>

#include "render/sensor_faults.h"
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

// The camera faults on one 640x480 pair (render/sensor_faults.h): 0 noise only (read + shot),
// 1 blur only (sigma 1.5 px), 2 every image fault.
void BM_ApplyImageFaults(benchmark::State& state) {
  CameraRig rig;
  StereoRenderer renderer(rig, test::town_street());
  const StereoFrame clean = renderer.render(RigPose{0, -1.6, 0.0}, test::town_traffic());
  ImageFaults faults;
  if (state.range(0) != 1) faults.read_noise_grey = 2, faults.shot_noise_e_per_grey = 10;
  if (state.range(0) != 0) faults.blur_sigma_px = 1.5;
  if (state.range(0) == 2) faults.vignetting = 0.5, faults.right_gain = 0.9;
  StereoFrame frame = clean;
  std::uint64_t seed = 1;
  for (auto _ : state) {
    frame.left = clean.left;
    frame.right = clean.right;
    apply_image_faults(faults, rig, seed++, frame);
    benchmark::DoNotOptimize(frame.left.data());
  }
}
BENCHMARK(BM_ApplyImageFaults)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace pgt::render

BENCHMARK_MAIN();
