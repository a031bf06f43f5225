// One side of the A/B comparison of two versions of tracker_grid (see scripts/ab_tracker.sh):
// compiled once per version with -Dpgt=pgt_<side> (so that both versions link into one binary)
// and -DPGT_AB_SIDE=<side>, against that version's headers. It runs the benchmarks' urban scene
// (urban_scene.h) at N_C = 50 and times one cycle per call.
#include <chrono>
#include <cstddef>
#include <type_traits>
#include <vector>

#include "tracker/grid/particle_grid.h"
#include "urban_scene.h"

#define PGT_AB_CAT2(a, b) a##b
#define PGT_AB_CAT(a, b) PGT_AB_CAT2(a, b)
#define PGT_AB_NAME(name) PGT_AB_CAT(name, PGT_AB_CAT(_, PGT_AB_SIDE))

namespace {

// The version's tracker at the default config: given a generator seeded with config.seed where it
// takes one from its caller, or built from the config alone as before that change (same stream).
template <class Grid, class Rng>
Grid make_grid(const pgt::grid::TrackerConfig& config, Rng& rng) {
  if constexpr (std::is_constructible_v<Grid, const pgt::grid::TrackerConfig&, Rng&>)
    return Grid(config, rng);
  else
    return Grid(config);
}

struct Side {
  pgt::grid::Rng rng{pgt::grid::TrackerConfig{}.seed};
  pgt::grid::ParticleGrid grid = make_grid<pgt::grid::ParticleGrid>(pgt::grid::TrackerConfig{}, rng);
  std::vector<pgt::grid::MeasurementGrid> frames = pgt::grid::testing::urban_sequence(grid.config().grid);
};
Side* side = nullptr;

}  // namespace

extern "C" void PGT_AB_NAME(ab_setup)() { side = new Side; }

// One cycle on frame k of the replayed sequence: its time in ms; *particles gets the population.
extern "C" double PGT_AB_NAME(ab_step)(int k, std::size_t* particles) {
  const pgt::grid::Odometry ego{pgt::grid::testing::kUrbanEgoSpeed, 0.0, pgt::grid::testing::kUrbanDt};
  const auto& frame = side->frames[static_cast<std::size_t>(k) % side->frames.size()];
  const auto t0 = std::chrono::steady_clock::now();
  side->grid.step(frame, ego);
  const auto t1 = std::chrono::steady_clock::now();
  *particles = side->grid.stats().total;
  return std::chrono::duration<double, std::milli>(t1 - t0).count();
}

// BM_ParticleStream's loop (one read and one write) over n particles of this version: ms.
extern "C" double PGT_AB_NAME(ab_stream)(std::size_t n) {
  static std::vector<pgt::grid::Particle> particles;
  particles.resize(n);
  const auto t0 = std::chrono::steady_clock::now();
  for (pgt::grid::Particle& p : particles) p.x_m += p.vx_mps * 0.05f;
  asm volatile("" : : "r"(particles.data()) : "memory");
  const auto t1 = std::chrono::steady_clock::now();
  return std::chrono::duration<double, std::milli>(t1 - t0).count();
}
