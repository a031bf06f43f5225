// The object layer's cost per frame (docs/tracks.md; the bound is 1 ms a frame on urban_mixed,
// whose frames hold 10-30 obstacles): a street of parked and moving boxes seen by a perfect sensor.
// Not run by ctest: `build/tests/tracker/objects/objects_benchmarks`.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "tests/tracker/objects/box_world.h"
#include "tracker/objects/object_tracker.h"

namespace pgt::objects {
namespace {

std::vector<test::BoxWorld> street(int boxes, int frame) {
  std::vector<test::BoxWorld> out;
  for (int b = 0; b < boxes; ++b) {
    const double side = b % 2 ? 4.5 : -4.5, z = 6.0 + 34.0 * (b / 2) / std::max(1, boxes / 2);
    const double speed = b % 3 == 0 ? 8.0 : 0.0;  // every third one drives away along its lane
    out.push_back({{side, z + speed * 0.05 * frame}, 1.5707963});
  }
  return out;
}

void BM_ObjectTrackerStep(benchmark::State& state) {
  const int boxes = static_cast<int>(state.range(0));
  const ObjectConfig config;
  const SensorView view;
  // 40 frames of clusters, made once.
  std::vector<std::vector<Cluster>> frames;
  for (int k = 0; k < 40; ++k) {
    std::vector<Cluster> clusters;
    for (const auto& box : street(boxes, k))
      if (auto points = box.visible_points(view, 0.02); points.size() > 10) clusters.push_back(bin_points(points, config.cell_m));
    frames.push_back(std::move(clusters));
  }
  ObjectTracker tracker(config, view);
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(tracker.step(frames[k % frames.size()], grid::Odometry{0.0, 0.0, 0.05}));
    if (++k % frames.size() == 0) tracker = ObjectTracker(config, view);
  }
  state.SetLabel(std::to_string(boxes) + " boxes");
}
BENCHMARK(BM_ObjectTrackerStep)->Arg(10)->Arg(30)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace pgt::objects

BENCHMARK_MAIN();
