// Timing of the stereo front end at 640x480 with 64 disparities (issue budget: 35 ms per
// frame on the 2-core machine). Each step is timed alone on the same analytic street frame,
// and the whole front end once more, reporting its own per-step split as counters.
#include <benchmark/benchmark.h>
#include <opencv2/core/utility.hpp>

#include "tests/tracker/stereo/test_worlds.h"
#include "tracker/stereo/front_end.h"

namespace pgt::stereo {
namespace {

const testing::RenderedPair& frame() {
  static const testing::RenderedPair f = testing::render(testing::street_world(), testing::default_camera());
  return f;
}

// Arg: discontinuity_radius_px (0: SGBM and the texture check alone; 3: the default filter).
void BM_Disparity(benchmark::State& state) {
  StereoConfig config;
  config.discontinuity_radius_px = static_cast<int>(state.range(0));
  DisparityMatcher matcher(testing::default_camera(), config);
  for (auto _ : state) benchmark::DoNotOptimize(matcher.compute(frame().left, frame().right));
  state.counters["opencv_threads"] = cv::getNumThreads();
}
BENCHMARK(BM_Disparity)->Arg(0)->Arg(3)->Unit(benchmark::kMillisecond);

void BM_Points(benchmark::State& state) {
  DisparityMatcher matcher(testing::default_camera(), StereoConfig{});
  const cv::Mat disparity = matcher.compute(frame().left, frame().right);
  for (auto _ : state) {
    benchmark::DoNotOptimize(points_from_disparity(disparity, testing::default_camera(), StereoConfig{}));
  }
}
BENCHMARK(BM_Points)->Unit(benchmark::kMillisecond);

void BM_RoadElevationGrid(benchmark::State& state) {
  DisparityMatcher matcher(testing::default_camera(), StereoConfig{});
  const StereoConfig config;
  const PointCloud cloud = points_from_disparity(matcher.compute(frame().left, frame().right),
                                                 testing::default_camera(), config);
  const grid::GridGeometry g;
  const auto in_view = field_of_view(testing::default_camera(), g, config);
  const int step = static_cast<int>(state.range(0));
  for (auto _ : state) {
    const RoadPlane road = fit_road(cloud, config);
    if (step == 0) continue;
    const ElevationMap map = build_elevation_map(cloud, road, g, config);
    if (step == 1) continue;
    benchmark::DoNotOptimize(obstacle_grid(map, testing::default_camera(), config, in_view));
  }
  state.SetLabel(step == 0 ? "road" : step == 1 ? "road+elevation" : "road+elevation+grid");
}
BENCHMARK(BM_RoadElevationGrid)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

void BM_FrontEnd(benchmark::State& state) {
  StereoFrontEnd front_end(testing::default_camera(), StereoConfig{});
  StepTimings sum;
  for (auto _ : state) {
    const FrameResult result = front_end.process_stereo(frame().left, frame().right);
    sum.disparity_ms += result.timings.disparity_ms;
    sum.points_ms += result.timings.points_ms;
    sum.road_ms += result.timings.road_ms;
    sum.elevation_ms += result.timings.elevation_ms;
    sum.grid_ms += result.timings.grid_ms;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["disparity_ms"] = sum.disparity_ms / n;
  state.counters["points_ms"] = sum.points_ms / n;
  state.counters["road_ms"] = sum.road_ms / n;
  state.counters["elevation_ms"] = sum.elevation_ms / n;
  state.counters["grid_ms"] = sum.grid_ms / n;
}
BENCHMARK(BM_FrontEnd)->Unit(benchmark::kMillisecond);

void BM_IdealFrontEnd(benchmark::State& state) {
  StereoConfig config;
  config.sensor = Sensor::kIdeal;
  config.ideal_sigma_d_px = 0.25;
  StereoFrontEnd front_end(testing::default_camera(), config);
  std::uint64_t seed = 0;
  for (auto _ : state) benchmark::DoNotOptimize(front_end.process_depth(frame().depth, ++seed));
}
BENCHMARK(BM_IdealFrontEnd)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace pgt::stereo

BENCHMARK_MAIN();
