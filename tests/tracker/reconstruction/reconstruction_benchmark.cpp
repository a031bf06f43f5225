// Reconstruction time on a typical urban frame (issue target: at most 5 ms).
#include <benchmark/benchmark.h>

#include "tests/tracker/reconstruction/scene.h"
#include "tracker/reconstruction/reconstruction.h"

namespace pgt::recon {
namespace {

struct Frame {
  grid::CellEstimates cells;
  std::vector<Eigen::Vector3f> points;
  Frame() {
    std::mt19937 rng(7);
    points = test::urban_frame(cells, rng);
  }
};

const Frame& frame() {
  static const Frame f;
  return f;
}

void BM_AugmentPoints(benchmark::State& state) {
  const ReconstructionConfig config;
  for (auto _ : state) benchmark::DoNotOptimize(augment_points(frame().points, frame().cells, config));
  state.counters["points"] = static_cast<double>(frame().points.size());
}
BENCHMARK(BM_AugmentPoints)->Unit(benchmark::kMillisecond);

void BM_Reconstruct(benchmark::State& state) {
  ReconstructionConfig config;
  config.use_motion = state.range(0) != 0;
  const auto augmented = augment_points(frame().points, frame().cells, config);
  std::size_t objects = 0;
  for (auto _ : state) {
    const ReconstructionResult r = reconstruct(augmented, config);
    objects = r.objects.size();
    benchmark::DoNotOptimize(r.objects.data());
  }
  state.counters["obstacle_points"] = static_cast<double>(augmented.size());
  state.counters["objects"] = static_cast<double>(objects);
}
BENCHMARK(BM_Reconstruct)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);

// What the pipeline pays per frame: augmentation plus reconstruction.
void BM_AugmentAndReconstruct(benchmark::State& state) {
  const ReconstructionConfig config;
  for (auto _ : state) {
    const ReconstructionResult r = reconstruct(augment_points(frame().points, frame().cells, config), config);
    benchmark::DoNotOptimize(r.objects.data());
  }
}
BENCHMARK(BM_AugmentAndReconstruct)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace pgt::recon

BENCHMARK_MAIN();
