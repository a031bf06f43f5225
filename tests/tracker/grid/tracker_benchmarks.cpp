// Benchmarks of the tracking cycle (predict, measure, resample, initialise, estimates) on a
// synthetic "typical urban" scene, and the memory-speed baseline of one read and one write of
// a particle array of the same size, measured in the same run so that their ratio is meaningful.
#include <benchmark/benchmark.h>

#include <vector>

#include "urban_scene.h"
#include "tracker/grid/particle_grid.h"

namespace pgt::grid {
namespace {

using testing::urban_sequence;
constexpr int kSequence = testing::kUrbanFrames;  // frames of measurement replayed in a loop

constexpr Odometry kEgo{testing::kUrbanEgoSpeed, 0.0, testing::kUrbanDt};

// A tracker with N_C = state.range(0), after one pass of the sequence.
TrackerConfig config_for(const benchmark::State& state) {
  TrackerConfig config;
  config.particles_per_cell = static_cast<int>(state.range(0));
  return config;
}
void warm_up(ParticleGrid& grid, const std::vector<MeasurementGrid>& frames) {
  for (const MeasurementGrid& frame : frames) grid.step(frame, kEgo);
}

void BM_TrackingCycle(benchmark::State& state) {
  Rng rng(1);
  ParticleGrid grid(config_for(state), rng);
  const auto frames = urban_sequence(grid.config().grid);
  warm_up(grid, frames);
  std::size_t k = 0, particles = 0, cycles = 0, occupied = 0;
  for (const auto& f : frames)
    for (auto o : f.occupied) occupied += o;
  double predict = 0, sort = 0, weights = 0, resample = 0;  // the phases' ms (CycleStats)
  for (auto _ : state) {
    grid.step(frames[k], kEgo);
    benchmark::DoNotOptimize(grid.estimates().occupancy.data());
    particles += grid.particles().size();
    const CycleStats& s = grid.stats();
    predict += s.predict_ms;
    sort += s.sort_ms;
    weights += s.weights_ms;
    resample += s.resample_ms;
    ++cycles;
    k = (k + 1) % frames.size();
  }
  const auto n = static_cast<double>(cycles);
  state.counters["particles"] = static_cast<double>(particles) / n;
  // The guard figure, comparable across populations: particles through a whole cycle per second.
  state.counters["particles_per_s"] = benchmark::Counter(static_cast<double>(particles), benchmark::Counter::kIsRate);
  // Where the cycle goes, ms per cycle: prediction with the cell counts, sort, measurement model,
  // resampling with initialisation and estimates.
  state.counters["predict_ms"] = predict / n;
  state.counters["sort_ms"] = sort / n;
  state.counters["weights_ms"] = weights / n;
  state.counters["resample_ms"] = resample / n;
  state.counters["occupied_cells_pct"] = 100.0 * static_cast<double>(occupied) / (frames.size() * frames[0].occupied.size());
}
BENCHMARK(BM_TrackingCycle)->Arg(10)->Arg(25)->Arg(50)->Arg(100)->Unit(benchmark::kMillisecond);

// The same cycle with the prediction's portable code path (what a CPU without AVX2 runs).
void BM_TrackingCyclePortable(benchmark::State& state) {
  force_prediction_path(PredictionPath::kPortable);
  BM_TrackingCycle(state);
  force_prediction_path(PredictionPath::kFastest);
}
BENCHMARK(BM_TrackingCyclePortable)->Arg(50)->Unit(benchmark::kMillisecond);

// One read and one write of a particle array as large as the tracker's population at this N_C
// (its mean over the replayed sequence, which is what BM_TrackingCycle's counter reports).
void BM_ParticleStream(benchmark::State& state) {
  Rng rng(1);
  ParticleGrid grid(config_for(state), rng);
  const auto frames = urban_sequence(grid.config().grid);
  warm_up(grid, frames);
  std::size_t total = 0;
  for (int k = 0; k < 5 * kSequence; ++k) {
    grid.step(frames[static_cast<std::size_t>(k % kSequence)], kEgo);
    total += grid.particles().size();
  }
  const std::vector<Particle> sample = grid.particles().to_vector();
  std::vector<Particle> particles(total / (5 * kSequence));
  for (std::size_t i = 0; i < particles.size(); ++i) particles[i] = sample[i % sample.size()];
  for (auto _ : state) {
    for (Particle& p : particles) p.x_m += p.vx_mps * 0.05f;
    benchmark::DoNotOptimize(particles.data());
    benchmark::ClobberMemory();
  }
  state.counters["particles"] = static_cast<double>(particles.size());
}
BENCHMARK(BM_ParticleStream)->Arg(10)->Arg(25)->Arg(50)->Arg(100)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace pgt::grid

BENCHMARK_MAIN();
