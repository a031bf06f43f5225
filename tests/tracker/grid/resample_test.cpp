#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "tracker/grid/particle_grid.h"

namespace pgt::grid {
namespace {

struct Case {
  int n_oc, particles_per_cell;
  float w_occupied, w_free;
};

class ResampleTest : public ::testing::TestWithParam<Case> {};

// Over many seeds the count after resampling has mean P_OC N_C (eq. 13 and f_C): each particle
// gives Int(f) + Bernoulli(Frac f) copies (f > 1) or Bernoulli(f) (f < 1), so the count's
// variance is N_OC q (1 - q) with q the Bernoulli probability; the mean of M trials is within
// 4.5 standard errors.
TEST_P(ResampleTest, MeanCountMatchesPosteriorTimesCapacity) {
  const Case c = GetParam();
  std::vector<Particle> in(static_cast<std::size_t>(c.n_oc)), out(2 * static_cast<std::size_t>(c.particles_per_cell));
  const double p_oc = posterior_occupied(c.n_oc, c.particles_per_cell, c.w_occupied, c.w_free);
  const double expected = p_oc * c.particles_per_cell;
  const double f = expected / c.n_oc;
  const double q = f > 1.0 ? f - std::floor(f) : f;
  const double variance = c.n_oc * q * (1.0 - q);
  const int trials = 4000;
  double sum = 0.0;
  for (int seed = 1; seed <= trials; ++seed) {
    Rng rng(static_cast<std::uint64_t>(seed));
    sum += resample_cell(in.data(), c.n_oc, c.w_occupied, c.w_free, c.particles_per_cell, rng, out.data());
  }
  const double mean = sum / trials;
  EXPECT_NEAR(mean, expected, 4.5 * std::sqrt(variance / trials) + 1e-9)
      << "P_OC " << p_oc << " f_C " << f;
}

INSTANTIATE_TEST_SUITE_P(Cells, ResampleTest,
                         ::testing::Values(Case{20, 50, 0.7f, 0.3f},   // f = 1.52: duplication
                                           Case{20, 50, 0.2f, 0.8f},   // f = 0.36: removal
                                           Case{3, 50, 0.9f, 0.1f},    // f = 4.6 from a young cell
                                           Case{45, 50, 0.6f, 0.4f},   // near capacity
                                           Case{10, 25, 0.5f, 0.5f},   // no information: f = 1
                                           Case{50, 100, 0.05f, 0.95f}));

TEST(Resample, PosteriorIsEquation13) {
  EXPECT_NEAR(posterior_occupied(20, 50, 0.7, 0.3), 14.0 / (14.0 + 9.0), 1e-12);
  EXPECT_DOUBLE_EQ(posterior_occupied(50, 50, 0.1, 0.9), 1.0);       // N_FC = 0
  EXPECT_DOUBLE_EQ(posterior_occupied(10, 50, 0.0, 0.0), 10.0 / 50.0);  // no weight: unchanged
}

// The same through the whole cycle: a cell of a small grid with particles that do not move,
// weighted by a measurement, holds P_OC N_C particles on average after one step.
TEST(Resample, MeanCountThroughTheTrackingCycle) {
  TrackerConfig config;
  config.grid.rows = 12;
  config.grid.cols = 12;
  config.position_diffusion_m_per_sqrt_s = 0.0;
  config.velocity_diffusion_mps_per_sqrt_s = 0.0;
  config.use_visibility = config.use_distance_cue = false;
  config.particles_per_cell = 50;
  MeasurementGrid m(config.grid);
  const int cell = 6 * 12 + 6;
  // Near range the eq. 18 window is one cell; three rows make p(m|occ) = 1/3 in the cell.
  config.min_window_half_rows = 1;
  m.occupied[static_cast<std::size_t>(cell)] = 1;
  const int n_oc = 20;
  const double expected = posterior_occupied(n_oc, 50, 1.0 / 3.0, 2.0 / 3.0) * 50;
  const double f = expected / n_oc, q = f > 1.0 ? f - std::floor(f) : f;
  const int trials = 1500;
  double sum = 0;
  for (int seed = 1; seed <= trials; ++seed) {
    config.seed = static_cast<std::uint64_t>(seed);
    Rng tracker_rng(config.seed);
    ParticleGrid grid(config, tracker_rng);
    std::vector<Particle> particles(n_oc);
    for (auto& p : particles) {
      p.x_m = static_cast<float>(config.grid.col_centre_x(6));
      p.z_m = static_cast<float>(config.grid.row_centre_z(6));
    }
    grid.set_particles(particles);
    grid.step(m, {0.0, 0.0, 0.05});
    sum += grid.estimates().particles[static_cast<std::size_t>(cell)];
  }
  EXPECT_NEAR(sum / trials, expected, 4.5 * std::sqrt(n_oc * q * (1 - q) / trials));
}

}  // namespace
}  // namespace pgt::grid
