#include "tracker/grid/particle_grid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

#include "synthetic_world.h"
#include "urban_scene.h"

namespace pgt::grid {
namespace {

using testing::Box;

constexpr double kDt = 0.05;

// Occupancy-weighted mean velocity of the cells with a speed inside a window (metres).
struct RegionSpeed {
  double vx = 0, vz = 0, weight = 0;
  int particles = 0;
};
// Occupancy-weighted mean velocity of the cells marked in a mask.
RegionSpeed cells_speed(const CellEstimates& e, const std::vector<std::uint8_t>& mask) {
  RegionSpeed s;
  for (std::size_t i = 0; i < mask.size(); ++i) {
    if (!mask[i]) continue;
    s.particles += e.particles[i];
    if (!e.has_velocity[i]) continue;
    s.vx += e.occupancy[i] * e.vx[i];
    s.vz += e.occupancy[i] * e.vz[i];
    s.weight += e.occupancy[i];
  }
  if (s.weight > 0) {
    s.vx /= s.weight;
    s.vz /= s.weight;
  }
  return s;
}

RegionSpeed region_speed(const CellEstimates& e, double x0, double x1, double z0, double z1) {
  const GridGeometry& g = e.geometry;
  std::vector<std::uint8_t> mask(static_cast<std::size_t>(g.cell_count()), 0);
  for (int row = 0; row < g.rows; ++row) {
    for (int col = 0; col < g.cols; ++col) {
      const double x = g.col_centre_x(col), z = g.row_centre_z(row);
      mask[static_cast<std::size_t>(row * g.cols + col)] = x >= x0 && x <= x1 && z >= z0 && z <= z1;
    }
  }
  return cells_speed(e, mask);
}

// Mean position and mean speed of the particles inside a window.
struct ParticleSummary {
  int count = 0;
  double x = 0, z = 0, vx = 0, vz = 0;
};
ParticleSummary summarise(ParticleView particles, double x0, double x1, double z0, double z1) {
  ParticleSummary s;
  for (const Particle& p : particles) {
    if (p.x_m < x0 || p.x_m > x1 || p.z_m < z0 || p.z_m > z1) continue;
    ++s.count;
    s.x += p.x_m;
    s.z += p.z_m;
    s.vx += p.vx_mps;
    s.vz += p.vz_mps;
  }
  if (s.count > 0) {
    s.x /= s.count;
    s.z /= s.count;
    s.vx /= s.count;
    s.vz /= s.count;
  }
  return s;
}

// A static pole (a 2 x 2-cell post) seen from an ego on a circle of radius R (R = inf: straight).
void expect_static_point_stays(double radius, double speed) {
  TrackerConfig config;
  std::mt19937 rng(3);
  Rng tracker_rng(config.seed);
  ParticleGrid grid(config, tracker_rng);
  const double yaw_rate = std::isinf(radius) ? 0.0 : speed / radius;
  // World frame = ego frame at t = 0. The ego's pose after time t, and the pole's ego coordinates.
  // On the circle: 5 m outside the ego's path, 0.88 rad ahead around the centre, so that it crosses
  // the whole grid (x from -5.9 to +5 m) during the run, as in the paper's Fig. 12.
  const double wx = std::isinf(radius) ? 1.5 : -radius + (radius + 5.0) * std::cos(0.88);
  const double wz = std::isinf(radius) ? 30.0 : (radius + 5.0) * std::sin(0.88);
  auto pole_in_ego = [&](double t, double& x, double& z) {
    if (std::isinf(radius)) {
      x = wx;
      z = wz - speed * t;
      return;
    }
    const double phi = yaw_rate * t;
    const double px = -radius + radius * std::cos(phi), pz = radius * std::sin(phi);
    const double fx = -std::sin(phi), fz = std::cos(phi);
    const double dx = wx - px, dz = wz - pz;
    x = dx * fz - dz * fx;
    z = dx * fx + dz * fz;
  };
  int frames_checked = 0;
  for (int k = 0; k < 50; ++k) {
    double x, z;
    pole_in_ego(k * kDt, x, z);
    ASSERT_TRUE(config.grid.contains(x, z)) << "frame " << k << " at " << x << "," << z;
    const auto m = testing::ideal_measurement(config.grid, {{x, z, 0.3, 0.3}});
    const CellEstimates& e = grid.step(m, {speed, yaw_rate, kDt});
    if (k < 20) continue;  // convergence
    // The occupied cells stay on the pole: their occupancy-weighted centre is within one cell.
    double sx = 0, sz = 0, sw = 0;
    for (int i = 0; i < config.grid.cell_count(); ++i) {
      if (e.occupancy[static_cast<std::size_t>(i)] < 0.5f) continue;
      sx += e.occupancy[static_cast<std::size_t>(i)] * config.grid.col_centre_x(i % config.grid.cols);
      sz += e.occupancy[static_cast<std::size_t>(i)] * config.grid.row_centre_z(i / config.grid.cols);
      sw += e.occupancy[static_cast<std::size_t>(i)];
    }
    ASSERT_GT(sw, 0.0) << "frame " << k;
    EXPECT_NEAR(sx / sw, x, 0.1) << "frame " << k;
    EXPECT_NEAR(sz / sw, z, 0.1) << "frame " << k;
    const RegionSpeed s = region_speed(e, x - 0.2, x + 0.2, z - 0.2, z + 0.2);
    ASSERT_GT(s.weight, 0.0) << "frame " << k;
    EXPECT_LT(std::hypot(s.vx, s.vz), 0.3) << "frame " << k;
    ++frames_checked;
  }
  EXPECT_EQ(frames_checked, 30);
}

TEST(ParticleGrid, StaticPointSeenDrivingStraightStaysStatic) {
  expect_static_point_stays(std::numeric_limits<double>::infinity(), 10.0);
}

TEST(ParticleGrid, StaticPointSeenFromACircleStaysStatic) {
  expect_static_point_stays(25.0, 30.0 / 3.6);  // radius 25 m at 30 km/h
}

// An object moving at a known velocity, seen through a stereo-like measurement (visible faces,
// depth spread of eq. 15), from a stationary ego. Its speed is that of the cells truth gives it:
// the visible faces without the spread. A face parallel to the motion cannot tell the speed
// along it (the aperture problem), so the objects here show faces across their motion.
struct MovingCase {
  double x, z, vx, vz, size_x, size_z;
};
class MovingObject : public ::testing::TestWithParam<MovingCase> {};

struct Convergence {
  int lag = -1;                   // frames, docs/outputs.md's speed_lag_frames, a 2 km/h band
  double bias_x = 0, bias_z = 0;  // mean error after the lag, km/h
  double mae = 0;                 // mean absolute error after the lag, km/h
};

Convergence track_moving_object(const MovingCase& c, std::uint64_t seed) {
  TrackerConfig config;
  config.seed = seed;
  Rng tracker_rng(config.seed);
  ParticleGrid grid(config, tracker_rng);
  std::mt19937 rng(static_cast<unsigned>(seed));
  double x = c.x, z = c.z;
  std::vector<double> error_kmh, error_x, error_z;
  for (int k = 0; k < 60; ++k, x += c.vx * kDt, z += c.vz * kDt) {
    const Box object{x, z, c.size_x, c.size_z};
    const auto m = testing::stereo_measurement(config.grid, {object}, {}, rng);
    const CellEstimates& e = grid.step(m, {0.0, 0.0, kDt});
    testing::StereoSpread exact;
    exact.disparity_sigma_px = 0.0;
    const auto truth = testing::stereo_measurement(config.grid, {object}, exact, rng);
    const RegionSpeed s = cells_speed(e, truth.occupied);
    error_x.push_back(3.6 * (s.vx - c.vx));
    error_z.push_back(3.6 * (s.vz - c.vz));
    error_kmh.push_back(s.weight > 0 ? std::hypot(error_x.back(), error_z.back()) : 1e9);
  }
  Convergence out;
  for (int k = 0; k + 10 <= static_cast<int>(error_kmh.size()) && out.lag < 0; ++k) {
    bool stays = true;
    for (int j = k; j < k + 10; ++j) stays = stays && error_kmh[static_cast<std::size_t>(j)] < 2.0;
    if (stays) out.lag = k;
  }
  if (out.lag < 0) return out;
  const double n = static_cast<double>(error_kmh.size()) - out.lag;
  for (std::size_t k = static_cast<std::size_t>(out.lag); k < error_kmh.size(); ++k) {
    out.bias_x += error_x[k] / n;
    out.bias_z += error_z[k] / n;
    out.mae += error_kmh[k] / n;
  }
  return out;
}

struct ConvergenceBounds {
  int lag_frames;
  double mae_kmh, mean_error_kmh;
};

// Over five seeds: every run converges within the lag bound to a mean absolute error below the
// MAE bound, and the estimate is unbiased: the error averaged over the runs is within the mean
// error bound of the true velocity.
void expect_convergence(const MovingCase& c, const ConvergenceBounds& bounds) {
  double bias_x = 0, bias_z = 0;
  const int runs = 5;
  for (int seed = 1; seed <= runs; ++seed) {
    const Convergence r = track_moving_object(c, static_cast<std::uint64_t>(seed));
    ASSERT_GE(r.lag, 0) << "seed " << seed << " never converged";
    EXPECT_LE(r.lag, bounds.lag_frames) << "seed " << seed;
    EXPECT_LT(r.mae, bounds.mae_kmh) << "seed " << seed;
    bias_x += r.bias_x / runs;
    bias_z += r.bias_z / runs;
  }
  EXPECT_LT(std::hypot(bias_x, bias_z), bounds.mean_error_kmh) << "mean error over the runs, km/h";
}

TEST_P(MovingObject, ConvergesToItsVelocity) { expect_convergence(GetParam(), {25, 1.2, 0.5}); }

// An approaching object converges more slowly with the journal's visibility model: particles
// slower than the object fall behind its visible face into the obstructed cells, where nothing
// weighs them, and keep the estimate low for longer (seen at 18 m: lags of 17-18 frames on
// average, and a mean error near 0.5 km/h). The runs vary widely: over 1 000 seeds, 5-10 % of
// them take more than 40 frames or end with an MAE above 1.6 km/h. So this bounds statistics of
// twenty seeds rather than every run of a few: over 50 disjoint sets of twenty seeds (with this
// release's random stream and the one before it), at least 15 runs were within both bounds,
// median lags were at most 22.5 frames, median MAEs at most 1.15 km/h and the mean error over
// the runs at most 0.98 km/h. A change to the behaviour shows; a change of random stream does not.
TEST(MovingObjectApproaching, ConvergesWithinTheJournalModelsLongerLag) {
  const MovingCase c{1.0, 18.0, 0.0, -4.0, 1.8, 4.2};
  const int runs = 20;
  int within = 0, converged = 0;
  double bias_x = 0, bias_z = 0;
  std::vector<double> lags, maes;  // (a run that never converges counts as the worst)
  for (int seed = 1; seed <= runs; ++seed) {
    const Convergence r = track_moving_object(c, static_cast<std::uint64_t>(seed));
    lags.push_back(r.lag < 0 ? 1e9 : r.lag);
    maes.push_back(r.lag < 0 ? 1e9 : r.mae);
    if (r.lag < 0) continue;
    ++converged;
    within += r.lag <= 40 && r.mae < 1.6 ? 1 : 0;
    bias_x += r.bias_x;
    bias_z += r.bias_z;
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
  };
  EXPECT_GE(within, 14) << "runs within 40 frames and 1.6 km/h, of " << runs;
  EXPECT_LE(median(lags), 28.0) << "median lag, frames";
  EXPECT_LT(median(maes), 1.35) << "median MAE, km/h";
  ASSERT_GT(converged, 0);
  EXPECT_LT(std::hypot(bias_x, bias_z) / converged, 1.2) << "mean error over the runs, km/h";
}

INSTANTIATE_TEST_SUITE_P(Objects, MovingObject,
                         ::testing::Values(MovingCase{0.5, 8.0, -0.3, 6.0, 1.8, 4.2},     // a car driving away
                                           MovingCase{-4.0, 12.0, 1.5, 0.0, 0.6, 0.6}));  // a pedestrian crossing

// An object crossing behind a nearer static wall, hidden for about a second: with the visibility
// model its particles and their velocity survive; without it the "free" measurement kills them.
struct OcclusionOutcome {
  ParticleSummary hidden;  // at the end of the full occlusion
  int visible_particles_before = 0;
};
OcclusionOutcome run_occlusion(bool use_visibility) {
  TrackerConfig config;
  config.use_visibility = use_visibility;
  Rng tracker_rng(config.seed);
  ParticleGrid grid(config, tracker_rng);
  const double vx = 4.0, z = 20.0, width = 1.0, depth = 0.6;
  const Box wall{0.0, 10.0, 2.4, 0.3};  // shadow at 20 m: x in [-2.4, 2.4]
  OcclusionOutcome out;
  double x = -5.6;
  for (int k = 0; k < 90; ++k, x += vx * kDt) {
    // Ideal measurement of the wall and of the object's cells that are not in the shadow.
    auto m = testing::ideal_measurement(config.grid, {wall});
    const auto object = testing::ideal_measurement(config.grid, {{x, z, width, depth}});
    for (int i = 0; i < config.grid.cell_count(); ++i) {
      const double cx = config.grid.col_centre_x(i % config.grid.cols), cz = config.grid.row_centre_z(i / config.grid.cols);
      const bool shadowed = std::abs(cx / cz) < (wall.size_x_m / 2) / (wall.z_m - wall.size_z_m / 2);
      if (object.occupied[static_cast<std::size_t>(i)] && !shadowed) m.occupied[static_cast<std::size_t>(i)] = 1;
    }
    grid.step(m, {0.0, 0.0, kDt});
    const bool fully_hidden_next = std::abs(x + vx * kDt) + width / 2 < 2.4 * (z - depth / 2) / z;
    if (x < -3.0) out.visible_particles_before = summarise(grid.particles(), x - 1, x + 1, z - 1, z + 1).count;
    if (std::abs(x) + width / 2 < 2.4 * (z - depth / 2) / z && !fully_hidden_next) {
      out.hidden = summarise(grid.particles(), x - 1.5, x + 1.5, z - 1.5, z + 1.5);
      return out;
    }
  }
  ADD_FAILURE() << "the object never left the shadow";
  return out;
}

TEST(ParticleGrid, OccludedObjectKeepsParticlesAndVelocityWithVisibility) {
  const OcclusionOutcome with = run_occlusion(true);
  ASSERT_GT(with.visible_particles_before, 200);
  EXPECT_GT(with.hidden.count, with.visible_particles_before / 3);
  EXPECT_NEAR(with.hidden.vx, 4.0, 1.0);
  EXPECT_NEAR(with.hidden.vz, 0.0, 1.0);
  const OcclusionOutcome without = run_occlusion(false);
  EXPECT_LT(without.hidden.count, without.visible_particles_before / 20);
}

TEST(ParticleGrid, SameSeedGivesTheSameParticlesBitForBit) {
  auto run = [](std::uint64_t seed) {
    TrackerConfig config;
    config.seed = seed;
    Rng tracker_rng(config.seed);
    ParticleGrid grid(config, tracker_rng);
    std::mt19937 rng(9);
    for (int k = 0; k < 15; ++k) {
      const auto m = testing::stereo_measurement(config.grid, {{1.0, 12.0 + 0.3 * k, 1.8, 4.0}, {-3.0, 25.0, 0.6, 0.6}}, {}, rng);
      grid.step(m, {5.0, 0.1, kDt});
    }
    return grid.particles().to_vector();
  };
  const auto a = run(42), b = run(42), c = run(43);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(a.size(), 1000u);
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(Particle)), 0);
  EXPECT_TRUE(a.size() != c.size() || std::memcmp(a.data(), c.data(), a.size() * sizeof(Particle)) != 0);
}

// The tracker draws from the generator its caller gives it and reads no seed of its own: the same
// generator's seed gives the same particles whatever config.seed says, another one other particles.
TEST(ParticleGrid, DrawsFromItsCallersGenerator) {
  auto run = [](std::uint64_t config_seed, std::uint64_t rng_seed) {
    TrackerConfig config;
    config.seed = config_seed;
    Rng tracker_rng(rng_seed);
    ParticleGrid grid(config, tracker_rng);
    std::mt19937 rng(9);
    for (int k = 0; k < 10; ++k) {
      const auto m = testing::stereo_measurement(config.grid, {{1.0, 12.0 + 0.3 * k, 1.8, 4.0}}, {}, rng);
      grid.step(m, {5.0, 0.1, kDt});
    }
    return grid.particles().to_vector();
  };
  const auto a = run(1, 42), b = run(7, 42), c = run(42, 43);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(a.size(), 1000u);
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(Particle)), 0);
  EXPECT_TRUE(a.size() != c.size() || std::memcmp(a.data(), c.data(), a.size() * sizeof(Particle)) != 0);
}

// FNV-1a, 64 bit, over raw bytes: a fingerprint of a run's exact floats.
std::uint64_t fnv1a(const void* data, std::size_t size, std::uint64_t hash = 0xcbf29ce484222325ULL) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i) hash = (hash ^ bytes[i]) * 0x100000001b3ULL;
  return hash;
}
template <typename T>
std::uint64_t fnv1a(const std::vector<T>& v, std::uint64_t hash) {
  return fnv1a(v.data(), v.size() * sizeof(T), hash);
}

// The seeded run's particles, ages and cell estimates, pinned to the bits of the release that
// introduced this test: a rewrite of the cycle (prediction, resampling, initialisation, estimates)
// that claims the same particles bit for bit must keep this value. The benchmarks' urban scene
// with a turning ego, so that rotation, particles leaving the grid, duplication, removal,
// administrative removal and initialisation all take part.
TEST(ParticleGrid, SeededUrbanRunMatchesItsChecksum) {
  TrackerConfig config;
  config.seed = 11;
  Rng tracker_rng(config.seed);
  ParticleGrid grid(config, tracker_rng);
  const auto frames = testing::urban_sequence(config.grid);
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  std::size_t over_capacity = 0, initialised = 0;
  for (int k = 0; k < 60; ++k) {
    const CellEstimates& e = grid.step(frames[static_cast<std::size_t>(k) % frames.size()], {8.0, 0.15, kDt});
    over_capacity += grid.stats().over_capacity;
    initialised += grid.stats().initialised;
    if (k % 20 != 19) continue;
    const ParticleView particles = grid.particles();
    hash = fnv1a(particles.data(), particles.size() * sizeof(Particle), hash);
    for (std::size_t i = 0; i < particles.size(); ++i) {
      const std::uint32_t age = grid.age(i);
      hash = fnv1a(&age, sizeof age, hash);
    }
    for (const auto* field : {&e.occupancy, &e.vx, &e.vz, &e.var_vx, &e.var_vz, &e.cov_vxvz}) hash = fnv1a(*field, hash);
    hash = fnv1a(e.particles, fnv1a(e.has_velocity, fnv1a(e.dynamic, fnv1a(e.label, hash))));
  }
  EXPECT_GT(over_capacity, 0u);
  EXPECT_GT(initialised, 0u);
  EXPECT_EQ(hash, 0xb4f23bf1fc03204bULL) << std::hex << "0x" << hash;
}

// The prediction has a portable path (one particle at a time) and an AVX2 one (eight at once); a
// seeded run must give the same particles on any machine, so both must give the same bits. (The
// AVX2 path is skipped where the CPU lacks it.) Turning ego, velocities of both signs, and
// particles leaving the grid all go through each.
TEST(ParticleGrid, EveryPredictionPathGivesTheSameBits) {
  auto run = [](PredictionPath path) {
    force_prediction_path(path);
    TrackerConfig config;
    config.seed = 5;
    Rng tracker_rng(config.seed);
    ParticleGrid grid(config, tracker_rng);
    std::mt19937 rng(4);
    for (int k = 0; k < 25; ++k) {
      const auto m = testing::stereo_measurement(
          config.grid, {{1.0, 12.0 - 0.5 * k, 1.8, 4.0}, {-3.0 + 0.1 * k, 25.0, 0.6, 0.6}, {5.5, 3.0, 1.0, 4.0}}, {}, rng);
      grid.step(m, {7.0, 0.3, kDt});
    }
    force_prediction_path(PredictionPath::kFastest);
    return grid.particles().to_vector();
  };
  const auto portable = run(PredictionPath::kPortable);
  ASSERT_GT(portable.size(), 1000u);
  if (!prediction_path_available(PredictionPath::kAvx2)) GTEST_SKIP() << "no AVX2 on this CPU";
  const auto simd = run(PredictionPath::kAvx2);
  ASSERT_EQ(simd.size(), portable.size());
  EXPECT_EQ(std::memcmp(simd.data(), portable.data(), simd.size() * sizeof(Particle)), 0);
}

// The feedback from above the grid: inside the hint's oriented box, the given share of the particles
// gets a velocity drawn from the hint's normal distribution; outside it nothing moves; positions
// stay; and a seeded tracker draws the same.
TEST(ParticleGrid, SteerRedrawsTheGivenShareOfTheVelocitiesInsideTheHintsBox) {
  TrackerConfig config;
  std::vector<Particle> particles(40000);
  std::mt19937 place(11);
  std::uniform_real_distribution<float> x(-4.0f, 4.0f), z(10.0f, 20.0f);
  for (Particle& p : particles) p = {x(place), z(place), 0.5f, -0.25f};
  VelocityHint h;
  h.x_m = 0.5, h.z_m = 15.0, h.axis_rad = 30 * 3.14159265358979 / 180, h.half_length_m = 2.0, h.half_width_m = 1.0;
  h.vx_mps = 3.0, h.vz_mps = -5.0, h.var_vx = 0.25, h.var_vz = 0.16, h.cov_vxvz = 0.05;
  auto inside = [&](const Particle& p) {
    const double dx = p.x_m - h.x_m, dz = p.z_m - h.z_m, c = std::cos(h.axis_rad), s = std::sin(h.axis_rad);
    return std::abs(dx * c + dz * s) <= h.half_length_m && std::abs(-dx * s + dz * c) <= h.half_width_m;
  };
  auto steered = [&](double fraction) {
    Rng rng(config.seed);
    ParticleGrid grid(config, rng);
    grid.set_particles(particles);
    grid.steer({h}, fraction);
    return grid.particles().to_vector();
  };
  const auto out = steered(0.4);
  ASSERT_EQ(out.size(), particles.size());
  int in = 0, changed = 0;
  double mx = 0, mz = 0, sxx = 0, szz = 0, sxz = 0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    ASSERT_EQ(out[i].x_m, particles[i].x_m);
    ASSERT_EQ(out[i].z_m, particles[i].z_m);
    const bool same = out[i].vx_mps == particles[i].vx_mps && out[i].vz_mps == particles[i].vz_mps;
    if (!inside(particles[i])) {
      ASSERT_TRUE(same) << i;
      continue;
    }
    ++in;
    if (same) continue;
    ++changed;
    mx += out[i].vx_mps, mz += out[i].vz_mps;
    sxx += out[i].vx_mps * out[i].vx_mps, szz += out[i].vz_mps * out[i].vz_mps, sxz += out[i].vx_mps * out[i].vz_mps;
  }
  // The box is 8 m^2 of the 80: about 4,000 particles, 40 % of them redrawn (binomial sd 31).
  ASSERT_GT(in, 3500);
  EXPECT_NEAR(static_cast<double>(changed) / in, 0.4, 0.03);
  mx /= changed, mz /= changed;
  EXPECT_NEAR(mx, 3.0, 0.03);
  EXPECT_NEAR(mz, -5.0, 0.03);
  EXPECT_NEAR(sxx / changed - mx * mx, 0.25, 0.025);
  EXPECT_NEAR(szz / changed - mz * mz, 0.16, 0.016);
  EXPECT_NEAR(sxz / changed - mx * mz, 0.05, 0.01);
  const auto again = steered(0.4);
  EXPECT_EQ(std::memcmp(again.data(), out.data(), out.size() * sizeof(Particle)), 0);
  const auto none = steered(0.0);
  EXPECT_EQ(std::memcmp(none.data(), particles.data(), particles.size() * sizeof(Particle)), 0);
}

// Ages count the cycles a particle (or the particle it was copied from) survived: particles given
// by set_particles are age 0 and one cycle older after each step, new ones start at 0.
TEST(ParticleGrid, AgesCountTheCyclesSurvived) {
  TrackerConfig config;
  Rng tracker_rng(config.seed);
  ParticleGrid grid(config, tracker_rng);
  std::vector<Particle> particles(400);
  std::mt19937 place(3);
  std::uniform_real_distribution<float> x(-2.0f, 2.0f), z(14.0f, 18.0f);
  for (Particle& p : particles) {
    p.x_m = x(place);
    p.z_m = z(place);
  }
  grid.set_particles(particles);
  for (std::size_t i = 0; i < grid.particles().size(); ++i) ASSERT_EQ(grid.age(i), 0u);
  std::mt19937 rng(6);
  const std::uint32_t steps = 5;
  for (std::uint32_t k = 0; k < steps; ++k) grid.step(testing::stereo_measurement(config.grid, {{0.0, 16.0, 4.0, 4.0}}, {}, rng), {0.0, 0.0, kDt});
  std::uint32_t oldest = 0, newest = steps;
  int survivors = 0;
  for (std::size_t i = 0; i < grid.particles().size(); ++i) {
    oldest = std::max(oldest, grid.age(i));
    newest = std::min(newest, grid.age(i));
    survivors += grid.age(i) == steps ? 1 : 0;
  }
  EXPECT_EQ(oldest, steps);
  EXPECT_EQ(newest, 0u);  // continuous initialisation keeps seeding the box's uncovered cells
  EXPECT_GT(survivors, 100);
}

TEST(ParticleGrid, NoCellHoldsMoreThanItsCapacity) {
  TrackerConfig config;
  config.particles_per_cell = 10;
  Rng tracker_rng(config.seed);
  ParticleGrid grid(config, tracker_rng);
  std::mt19937 rng(2);
  for (int k = 0; k < 20; ++k) {
    const auto m = testing::stereo_measurement(config.grid, {{0.0, 15.0 - 0.4 * k, 2.0, 4.0}}, {}, rng);
    const CellEstimates& e = grid.step(m, {8.0, 0.0, kDt});
    for (auto n : e.particles) ASSERT_LE(n, 10);
  }
}

TEST(ParticleGrid, SpeedLabelsFollowTheDirectionOfMotion) {
  TrackerConfig config;
  Rng tracker_rng(config.seed);
  ParticleGrid grid(config, tracker_rng);
  std::mt19937 rng(8);
  // Three objects: approaching, moving away, moving left; plus a static wall.
  double z_in = 30.0, z_out = 8.0, x_lat = 4.0;
  int frames = 0;
  for (; frames < 40; ++frames, z_in -= 8.0 * kDt, z_out += 8.0 * kDt, x_lat -= 3.0 * kDt) {
    const auto m = testing::stereo_measurement(
        config.grid, {{-3.5, z_in, 1.8, 4.0}, {3.0, z_out, 1.8, 4.0}, {x_lat, 20.0, 0.6, 0.6}, {0.0, 35.0, 4.0, 0.3}}, {}, rng);
    grid.step(m, {0.0, 0.0, kDt});
  }
  const CellEstimates& e = grid.estimates();
  auto dominant = [&](double x0, double x1, double z0, double z1) {
    int counts[5] = {0, 0, 0, 0, 0};
    for (int i = 0; i < config.grid.cell_count(); ++i) {
      const double x = config.grid.col_centre_x(i % config.grid.cols), z = config.grid.row_centre_z(i / config.grid.cols);
      if (x >= x0 && x <= x1 && z >= z0 && z <= z1) ++counts[static_cast<int>(e.label[static_cast<std::size_t>(i)])];
    }
    int best = 1;
    for (int l = 2; l < 5; ++l)
      if (counts[l] > counts[best]) best = l;
    return static_cast<SpeedLabel>(best);
  };
  EXPECT_EQ(dominant(-5.0, -2.0, z_in - 2.5, z_in + 2.5), SpeedLabel::kIncoming);
  EXPECT_EQ(dominant(1.5, 4.5, z_out - 2.5, z_out + 2.5), SpeedLabel::kOutgoing);
  EXPECT_EQ(dominant(x_lat - 1.0, x_lat + 1.0, 19.0, 21.5), SpeedLabel::kLateral);
  EXPECT_EQ(dominant(-2.0, 2.0, 34.0, 36.5), SpeedLabel::kStatic);
}

TEST(ParticleGrid, RejectsBadOdometryAndConfiguration) {
  TrackerConfig config;
  Rng tracker_rng(config.seed);
  ParticleGrid grid(config, tracker_rng);
  const MeasurementGrid m(config.grid);
  EXPECT_THROW(grid.step(m, {std::nan(""), 0.0, kDt}), std::invalid_argument);
  EXPECT_THROW(grid.step(m, {1.0, std::numeric_limits<double>::infinity(), kDt}), std::invalid_argument);
  EXPECT_THROW(grid.step(m, {1.0, 0.0, -0.05}), std::invalid_argument);
  EXPECT_THROW(grid.step(m, {1.0, 0.0, 0.0}), std::invalid_argument);
  try {
    grid.step(m, {std::nan(""), 0.0, kDt});
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("speed_mps"), std::string::npos);
  }
  TrackerConfig bad = config;
  bad.particles_per_cell = 0;
  EXPECT_THROW((ParticleGrid{bad, tracker_rng}), std::invalid_argument);
  bad = config;
  bad.grid.rows = 0;
  EXPECT_THROW((ParticleGrid{bad, tracker_rng}), std::invalid_argument);
}

}  // namespace
}  // namespace pgt::grid

namespace pgt::grid {
namespace {

// The third model (tracker.model=noise_aware) and its switches, each on its own against the
// journal model it departs from.
TrackerConfig noise_aware_config() {
  TrackerConfig config;
  EXPECT_FALSE(tracker_parameters().set(config, "tracker.model", "noise_aware").has_value());
  return config;
}

// Survival p_S: cells without information (here: none in view) lose each particle with 1 - p_S
// per cycle, so a population there decays as p_S^k; the journal keeps it whole.
TEST(NoiseAwareModel, CellsWithoutInformationKeepParticlesWithTheSurvivalProbability) {
  auto survivors = [](double p_s) {
    TrackerConfig config;
    config.survival_probability = p_s;
    Rng tracker_rng(config.seed);
    ParticleGrid grid(config, tracker_rng);
    std::vector<Particle> particles(2000);
    std::mt19937 place(5);
    std::uniform_real_distribution<float> x(-3.0f, 3.0f), z(10.0f, 30.0f);
    for (Particle& p : particles) p = {x(place), z(place), 0.0f, 0.0f};
    grid.set_particles(particles);
    MeasurementGrid m(config.grid);
    m.in_view.assign(m.occupied.size(), 0);
    for (int k = 0; k < 10; ++k) grid.step(m, {0.0, 0.0, kDt});
    return grid.particles().size();
  };
  EXPECT_EQ(survivors(1.0), 2000u);
  const double expected = 2000 * std::pow(0.9, 10);  // 697, binomial sd about 21
  EXPECT_NEAR(static_cast<double>(survivors(0.9)), expected, 80.0);
}

// Births (DOGM): an empty measured cell gets new particles in proportion to p_B, with speeds up to
// birth_speed_max, beyond the journal's initial |vx| <= 10 m/s; a cell the particles explain gets
// next to none.
TEST(NoiseAwareModel, BirthsFollowTheOccupancyTheParticlesDoNotExplain) {
  TrackerConfig config;
  config.birth_probability = 0.2;
  config.birth_speed_max_mps = 20.0;
  Rng tracker_rng(config.seed);
  ParticleGrid grid(config, tracker_rng);
  const auto m = testing::ideal_measurement(config.grid, {{0.0, 15.0, 2.0, 2.0}});  // 400 cells
  grid.step(m, {0.0, 0.0, kDt});
  const std::size_t first = grid.stats().initialised;
  EXPECT_GT(first, 400u * 5);  // more than the journal's 5 per cell: p_B N_C w / (...) ~ 10
  float fastest_vx = 0.0f;
  for (const Particle& p : grid.particles()) fastest_vx = std::max(fastest_vx, std::abs(p.vx_mps));
  EXPECT_GT(fastest_vx, 15.0f);
  for (int k = 0; k < 15; ++k) grid.step(m, {0.0, 0.0, kDt});
  EXPECT_LT(grid.stats().initialised, first / 10);  // the cells are full now: few births
}

// The stereo-noise test: a thin static post at 30 m, seen with eq. 15's depth noise, shows fewer
// dynamic cells with it; a pedestrian crossing at 10 m keeps its dynamic label.
TEST(NoiseAwareModel, DynamicLabelMustStandOutOfStereoNoise) {
  auto dynamic_fraction = [](double resolution_s, const Box& start, double vx) {
    TrackerConfig config;
    config.dynamic_resolution_s = resolution_s;
    Rng tracker_rng(config.seed);
    ParticleGrid grid(config, tracker_rng);
    std::mt19937 rng(12);
    int dynamic = 0, occupied = 0;
    Box b = start;
    for (int k = 0; k < 60; ++k, b.x_m += vx * kDt) {
      const CellEstimates& e = grid.step(testing::stereo_measurement(config.grid, {b}, {}, rng), {0.0, 0.0, kDt});
      if (k < 20) continue;
      for (std::size_t i = 0; i < e.dynamic.size(); ++i) {
        if (e.label[i] == SpeedLabel::kFree) continue;
        ++occupied;
        dynamic += e.dynamic[i];
      }
    }
    return occupied > 0 ? static_cast<double>(dynamic) / occupied : 0.0;
  };
  const Box post{1.0, 30.0, 0.3, 0.3};
  const double post_journal = dynamic_fraction(0.0, post, 0.0), post_aware = dynamic_fraction(0.4, post, 0.0);
  EXPECT_GT(post_journal, 0.1);  // the journal's 2-sigma rule alone: 23 % of the post's cells
  EXPECT_LT(post_aware, 0.65 * post_journal) << "journal " << post_journal;  // 13 %
  const Box pedestrian{-4.0, 10.0, 0.6, 0.6};
  EXPECT_GT(dynamic_fraction(0.4, pedestrian, 1.5), 0.8);
}

// Manoeuvre-aware process noise: an object driving away and accelerating at 2 m/s^2 is tracked
// with a smaller lag; a static pole stays static (moving particles alone get the extra noise).
double mean_ramp_error_kmh(double along_track, std::uint64_t seed) {
  TrackerConfig config;
  config.seed = seed;
  config.along_track_diffusion_mps_per_sqrt_s = along_track;
  Rng tracker_rng(config.seed);
  ParticleGrid grid(config, tracker_rng);
  std::mt19937 rng(static_cast<unsigned>(seed));
  double z = 8.0, vz = 4.0, error = 0.0;
  int n = 0;
  for (int k = 0; k < 60; ++k, z += vz * kDt, vz += (k >= 20 ? 2.0 : 0.0) * kDt) {
    const Box object{0.5, z, 1.8, 4.2};
    const CellEstimates& e = grid.step(testing::stereo_measurement(config.grid, {object}, {}, rng), {0.0, 0.0, kDt});
    testing::StereoSpread exact;
    exact.disparity_sigma_px = 0.0;
    const RegionSpeed s = cells_speed(e, testing::stereo_measurement(config.grid, {object}, exact, rng).occupied);
    if (k < 30 || s.weight <= 0) continue;
    error += 3.6 * (s.vz - vz);
    ++n;
  }
  return n > 0 ? error / n : 1e9;
}

TEST(NoiseAwareModel, ManoeuvreAwareNoiseShortensTheLagOfASpeedRamp) {
  double journal = 0, aware = 0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    journal += mean_ramp_error_kmh(0.0, seed) / 5;
    aware += mean_ramp_error_kmh(1.5, seed) / 5;
  }
  EXPECT_LT(journal, -1.0) << "the constant-velocity model lags the ramp";
  EXPECT_GT(aware, journal + 0.3) << "journal " << journal << " km/h, noise_aware " << aware;
}

TEST(NoiseAwareModel, TrackerConfigSelectsAndNamesTheModel) {
  const TrackerConfig aware = noise_aware_config();
  EXPECT_GT(aware.dynamic_resolution_s, 0.0);
  EXPECT_GT(aware.along_track_diffusion_mps_per_sqrt_s, 0.0);
  EXPECT_EQ(aware.init_vz_around_ego, TrackerConfig::InitAroundEgo::kSpanBothWays);
  EXPECT_TRUE(aware.use_visibility && aware.use_distance_cue && aware.use_particle_age);
  EXPECT_EQ(tracker_parameters().values(aware).front(), (std::pair<std::string, std::string>{"tracker.model", "noise_aware"}));
  TrackerConfig back = aware;
  EXPECT_FALSE(tracker_parameters().set(back, "tracker.model", "journal").has_value());
  EXPECT_EQ(back.dynamic_resolution_s, 0.0);
  EXPECT_EQ(back.along_track_diffusion_mps_per_sqrt_s, 0.0);
  EXPECT_EQ(back.init_vz_around_ego, TrackerConfig::InitAroundEgo::kFixed);  // the papers' fixed range
  EXPECT_EQ(tracker_parameters().values(back).front().second, "journal");
  EXPECT_EQ(tracker_parameters().values(TrackerConfig{}).front().second, "journal");  // the default stays the journal's
}

// New particles' forward speeds and the ego's (tracker.init_vz_around_ego): the fixed range
// [-20, 20] m/s, or widened by the ego's 27.8 m/s (100 km/h), both ways, or half shifted by it.
TEST(InitAroundEgo, BirthRangesFollowTheEgoSpeed) {
  using Around = TrackerConfig::InitAroundEgo;
  const double v = 100 / 3.6;
  auto births = [&](Around around, double ego_speed) {
    TrackerConfig config;
    config.init_vz_around_ego = around;
    Rng tracker_rng(config.seed);
    ParticleGrid grid(config, tracker_rng);
    grid.step(testing::ideal_measurement(config.grid, {{0.0, 15.0, 2.0, 2.0}}), {ego_speed, 0.0, kDt});
    std::vector<float> vz;
    for (const Particle& p : grid.particles()) vz.push_back(p.vz_mps);
    return vz;
  };
  auto fraction_above = [](const std::vector<float>& vz, float limit) {
    return static_cast<double>(std::count_if(vz.begin(), vz.end(), [&](float x) { return x > limit; })) / vz.size();
  };
  const auto fixed = births(Around::kFixed, v), span = births(Around::kSpanEgo, v);
  const auto both = births(Around::kSpanBothWays, v), mixture = births(Around::kMixtureEgo, v);
  const auto added = births(Around::kAddEgo, v);
  ASSERT_EQ(fixed.size(), 400u * 5);
  ASSERT_EQ(added.size(), 400u * 10);  // 5 in the fixed range, 5 more shifted by v
  EXPECT_GE(*std::min_element(added.begin(), added.end()), -20.0f);
  EXPECT_NEAR(fraction_above(added, 20.0f), 0.5 * v / 40, 0.03);
  EXPECT_LE(*std::max_element(fixed.begin(), fixed.end()), 20.0f);
  EXPECT_GE(*std::min_element(span.begin(), span.end()), -20.0f);
  EXPECT_LE(*std::max_element(span.begin(), span.end()), 20.0f + v);
  EXPECT_NEAR(fraction_above(span, 20.0f), v / (40 + v), 0.03);  // uniform over [-20, 47.8]
  EXPECT_NEAR(fraction_above(both, 20.0f), v / (40 + 2 * v), 0.03);
  EXPECT_NEAR(fraction_above(both, -20.0f - 1e-3f), 1 - v / (40 + 2 * v), 0.03);
  EXPECT_NEAR(fraction_above(mixture, 20.0f), 0.5 * v / 40, 0.03);  // half of them in [7.8, 47.8]
  EXPECT_GE(*std::min_element(mixture.begin(), mixture.end()), -20.0f);
  // A standing ego: the fixed range, draw for draw.
  for (const Around around : {Around::kSpanEgo, Around::kSpanBothWays, Around::kMixtureEgo, Around::kAddEgo})
    EXPECT_EQ(births(around, 0.0), births(Around::kFixed, 0.0));
}

// A car 20 m ahead at the ego's 100 km/h (standing still in the grid): the fixed range never holds
// its speed, the widened one converges on it.
TEST(InitAroundEgo, FollowsACarAtTheEgosRoadSpeed) {
  using Around = TrackerConfig::InitAroundEgo;
  const double v = 100 / 3.6;
  auto speed_after = [&](Around around, int frames) {
    TrackerConfig config;
    config.init_vz_around_ego = around;
    Rng tracker_rng(config.seed);
    ParticleGrid grid(config, tracker_rng);
    const auto m = testing::ideal_measurement(config.grid, {{0.0, 20.0, 1.8, 1.0}});
    for (int k = 0; k < frames; ++k) grid.step(m, {v, 0.0, kDt});
    return region_speed(grid.estimates(), -0.9, 0.9, 19.5, 20.5).vz;
  };
  const double fixed = speed_after(Around::kFixed, 30), span = speed_after(Around::kSpanEgo, 30);
  EXPECT_LT(fixed, v - 5) << "fixed " << fixed << " m/s";
  EXPECT_NEAR(span, v, 1.5) << "span " << span << " m/s";
  EXPECT_NEAR(speed_after(Around::kSpanBothWays, 30), v, 1.5);
  EXPECT_NEAR(speed_after(Around::kMixtureEgo, 30), v, 1.5);
  EXPECT_NEAR(speed_after(Around::kAddEgo, 30), v, 1.5);
}

}  // namespace
}  // namespace pgt::grid
