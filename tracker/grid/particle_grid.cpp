#include "tracker/grid/particle_grid.h"

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace pgt::grid {
namespace {

// Moves a uniformly chosen subset of k of the n particles to the front (partial Fisher-Yates).
void choose_random_subset(Particle* particles, int n, int k, Rng& rng) {
  for (int i = 0; i < k; ++i) {
    const int j = i + static_cast<int>(rng.below(static_cast<std::uint32_t>(n - i)));
    std::swap(particles[i], particles[j]);
  }
}

void check_odometry(const Odometry& odo) {
  if (!std::isfinite(odo.speed_mps)) throw std::invalid_argument("odometry.speed_mps is not finite");
  if (!std::isfinite(odo.yaw_rate_rps)) throw std::invalid_argument("odometry.yaw_rate_rps is not finite");
  if (!std::isfinite(odo.dt_s) || odo.dt_s <= 0.0)
    throw std::invalid_argument("odometry.dt_s must be a positive number, got " + std::to_string(odo.dt_s));
}

// Grows a buffer geometrically to hold at least n elements; never shrinks it.
#if defined(__GNUC__)
// GCC/Clang vector extension: a particle's (x, z, vx, vz) in one SIMD register.
typedef float Float4 __attribute__((vector_size(4 * sizeof(float))));
static_assert(offsetof(Particle, vz_mps) == 3 * sizeof(float), "x, z, vx, vz are consecutive");
#endif

void reserve_elements(std::vector<Particle>& buffer, std::size_t n) {
  if (buffer.size() < n) buffer.resize(std::max(n, buffer.size() + buffer.size() / 2));
}

}  // namespace

namespace {

// A draw of probability p from a 32-bit uniform word u: u < threshold(p), so P = threshold / 2^32,
// within 2^-32 of p.
std::uint64_t bernoulli_threshold(double p) {
  if (p <= 0.0) return 0;
  if (p >= 1.0) return std::uint64_t{1} << 32;
  return static_cast<std::uint64_t>(p * 4294967296.0);
}

// The algorithm Resample for one cell; next() gives the 32-bit uniform words, one per particle
// when f_C != 1 (see resample_cell). Both the public resample_cell and the tracking cycle use it.
template <typename Uniform32>
int resample_run(const Particle* particles, int n_oc, float w_occupied, float w_free, int particles_per_cell,
                 Uniform32&& next, Particle* out) {
  // f_C = N_RC / N_OC with N_RC = P_OC N_C and P_OC of eq. 13, in one division:
  // f_C = w_occ N_C / (w_occ N_OC + w_free (N_C - N_OC)); without weight P_OC = N_OC / N_C, f_C = 1.
  const double occ = static_cast<double>(w_occupied) * n_oc;
  const double all = occ + static_cast<double>(w_free) * (particles_per_cell - n_oc);
  const double f_c = all > 0.0 ? static_cast<double>(w_occupied) * particles_per_cell / all : 1.0;
  int written = 0;
  if (f_c > 1.0) {  // duplication: Int(f_C) certain copies (the particle itself among them) ...
    const int f_n = static_cast<int>(f_c);
    const std::uint64_t extra = bernoulli_threshold(f_c - f_n);  // ... and one more with probability Frac(f_C)
    if (f_n == 1) {  // the usual case, one or two copies: both written, the count says which stay
      for (int i = 0; i < n_oc; ++i) {
        out[written] = out[written + 1] = particles[i];
        written += next() < extra ? 2 : 1;
      }
    } else {
      for (int i = 0; i < n_oc; ++i) {
        const int copies = f_n + (next() < extra ? 1 : 0);
        for (int k = 0; k < copies; ++k) out[written++] = particles[i];
      }
    }
  } else if (f_c < 1.0) {  // removal with probability 1 - f_C
    const std::uint64_t keep = bernoulli_threshold(f_c);
    for (int i = 0; i < n_oc; ++i) {
      out[written] = particles[i];
      written += next() < keep ? 1 : 0;
    }
  } else {
    for (int i = 0; i < n_oc; ++i) out[i] = particles[i];  // (a loop: cells are too small for memmove)
    written = n_oc;
  }
  return written;
}

// Two 32-bit uniform words from each 64-bit word of a buffer filled ahead.
struct BufferedUniform32 {
  const std::uint64_t* words;
  std::size_t next_index = 0;
  std::uint64_t operator()() {
    const std::size_t k = next_index++;
    return (words[k >> 1] >> ((k & 1) * 32)) & 0xffffffffu;
  }
};

}  // namespace

int resample_cell(const Particle* particles, int n_oc, float w_occupied, float w_free, int particles_per_cell,
                  Rng& rng, Particle* out) {
  std::uint64_t word = 0;
  bool have_half = false;
  auto next = [&]() -> std::uint64_t {  // the low half of a word, then its high half
    if (have_half) {
      have_half = false;
      return word >> 32;
    }
    word = rng.next_u64();
    have_half = true;
    return word & 0xffffffffu;
  };
  return resample_run(particles, n_oc, w_occupied, w_free, particles_per_cell, next, out);
}

ParticleGrid::ParticleGrid(const TrackerConfig& config)
    : config_(config), model_(config), rng_(config.seed), lanes_(rng_) {
  estimates_.resize(config.grid);
  cell_start_.assign(static_cast<std::size_t>(config.grid.cell_count()) + 1, 0);
  cell_counts_.assign(static_cast<std::size_t>(config.grid.cell_count()) + 1, 0);
}

void ParticleGrid::set_particles(std::vector<Particle> particles) {
  count_ = particles.size();
  population_ = std::move(particles);
}

const CellEstimates& ParticleGrid::step(const MeasurementGrid& measurement, const Odometry& odometry) {
  check_odometry(odometry);
  stats_ = {};
  predict(odometry);  // eq. 3-8, removal outside the grid
  sort_by_cell(measurement);
  // Eq. 15-19 and the journal's cues; weights only where particles are or may be created.
  model_.compute(measurement, weights_, cell_start_.data());
  resample_initialise_estimate(measurement);  // eq. 9-14, Resample, section VII, eq. 1-2
  return estimates_;
}

void ParticleGrid::predict(const Odometry& odometry) {
  const RigidMotion2 motion = ego_motion(odometry);
  const float dt = static_cast<float>(odometry.dt_s);
  const float sigma_position = static_cast<float>(config_.position_diffusion_m_per_sqrt_s * std::sqrt(odometry.dt_s));
  const float sigma_velocity = static_cast<float>(config_.velocity_diffusion_mps_per_sqrt_s * std::sqrt(odometry.dt_s));
  const float c = static_cast<float>(motion.cos_psi), s = static_cast<float>(motion.sin_psi);
  const float tx = static_cast<float>(motion.tx_m), tz = static_cast<float>(motion.tz_m);
  const GridGeometry& g = config_.grid;
  const float x_min = static_cast<float>(g.x_min_m), z_min = static_cast<float>(g.z_min_m);
  const float inv_cell = static_cast<float>(1.0 / g.cell_size_m);
  const float cols = static_cast<float>(g.cols), rows = static_cast<float>(g.rows);
  const int grid_cols = g.cols;
#if defined(__GNUC__)
  const Float4 offset = {tx, tz, 0.0f, 0.0f}, cos4 = {c, c, c, c}, sin4 = {s, -s, s, -s};
  const Float4 dt4 = {dt, dt, 0.0f, 0.0f};
  const Float4 sigma4 = {sigma_position, sigma_position, sigma_velocity, sigma_velocity};
#endif
  const float* table = normal_quantile_table();
  constexpr std::uint64_t mask = (1u << kNormalTableBits) - 1;
  const auto cells = static_cast<std::uint32_t>(g.cell_count());
  // counts[c] is cell c's count; counts[cells] collects the particles that left the grid.
  std::fill(cell_counts_.begin(), cell_counts_.end(), 0u);
  std::uint32_t* counts = cell_counts_.data();
  if (rank_.size() < count_) rank_.resize(std::max(count_, rank_.size() + rank_.size() / 2));
  std::uint32_t* rank = rank_.data();
  Particle* particles = population_.data();
  // Random words for a block of particles first (SIMD lanes), then the transform of the block.
  constexpr std::size_t kBlock = 256;
  alignas(64) std::uint64_t words[kBlock];
  for (std::size_t b = 0; b < count_; b += kBlock) {
    const std::size_t n = std::min(kBlock, count_ - b);
    lanes_.fill(words, RngLanes::padded(n));
    Particle* block = particles + b;
    for (std::size_t i = 0; i < n; ++i) {
      Particle& p = block[i];
      const std::uint64_t bits = words[i];
      const float n0 = table[bits & mask], n1 = table[(bits >> 16) & mask];
      const float n2 = table[(bits >> 32) & mask], n3 = table[(bits >> 48) & mask];
#if defined(__GNUC__)
      // The same operations as the scalar code below, in the same order (so the same bits), on
      // the particle's (x, z, vx, vz) as one 4-lane vector.
      Float4 state;
      std::memcpy(&state, &p.x_m, sizeof state);
      state -= offset;
      const Float4 turned = cos4 * state + sin4 * __builtin_shufflevector(state, state, 1, 0, 3, 2);
      const Float4 drifted = turned + dt4 * __builtin_shufflevector(turned, turned, 2, 3, 2, 3);
      const Float4 noise = {n0, n1, n2, n3};
      const Float4 next = __builtin_shufflevector(drifted, turned, 0, 1, 6, 7) + sigma4 * noise;
      std::memcpy(&p.x_m, &next, sizeof next);
      const float col_f = (next[0] - x_min) * inv_cell, row_f = (next[1] - z_min) * inv_cell;
#else
      // Ego-motion compensation (eq. 3-7): rigid motion of position and velocity into the new frame.
      const float dx = p.x_m - tx, dz = p.z_m - tz;
      const float x_n = c * dx + s * dz, z_n = -s * dx + c * dz;
      const float vx = c * p.vx_mps + s * p.vz_mps, vz = -s * p.vx_mps + c * p.vz_mps;
      // Eq. 8: constant-velocity drift plus Gaussian diffusion with covariance Q (four 12-bit
      // quantile-table draws from one random word, see Rng::normal4).
      p.x_m = x_n + vx * dt + sigma_position * n0;
      p.z_m = z_n + vz * dt + sigma_position * n1;
      p.vx_mps = vx + sigma_velocity * n2;
      p.vz_mps = vz + sigma_velocity * n3;
      const float col_f = (p.x_m - x_min) * inv_cell, row_f = (p.z_m - z_min) * inv_cell;
#endif
      const bool inside = col_f >= 0.0f && row_f >= 0.0f && col_f < cols && row_f < rows;
      // (Converted only when inside: a float out of int's range does not convert.)
      const auto cell = static_cast<std::uint32_t>(static_cast<int>(inside ? row_f : 0.0f) * grid_cols +
                                                   static_cast<int>(inside ? col_f : 0.0f));
      p.cell = inside ? static_cast<std::int32_t>(cell) : -1;  // administrative removal outside the grid
      // The particle's rank among its cell's particles: where the sort puts it, with no
      // dependency from one particle to the next there.
      rank[b + i] = counts[inside ? cell : cells]++;
    }
  }
  const std::size_t kept = count_ - counts[cells];
  stats_.predicted = kept;
  stats_.left_grid = count_ - kept;
}

void ParticleGrid::sort_by_cell(const MeasurementGrid& measurement) {
  // Counting sort by cell: the exclusive prefix sum of the counts is where each cell starts.
  // The cells with particles or a raw obstacle are the ones the rest of the cycle visits.
  const std::size_t cells = cell_start_.size() - 1;
  if (measurement.occupied.size() != cells) throw std::invalid_argument("measurement grid: occupied has the wrong size");
  const std::uint8_t* occupied = measurement.occupied.data();
  active_cells_.clear();
  std::uint32_t offset = 0;
  for (std::size_t c = 0; c < cells; ++c) {
    cell_start_[c] = offset;
    const std::uint32_t n = cell_counts_[c];
    offset += n;
    if (n > 0 || occupied[c]) active_cells_.push_back(static_cast<std::uint32_t>(c));
  }
  cell_start_[cells] = offset;
  reserve_elements(sorted_, stats_.predicted);
  Particle* sorted = sorted_.data();
  const Particle* particles = population_.data();
  const std::uint32_t* start = cell_start_.data();
  const std::uint32_t* rank = rank_.data();
  for (std::size_t i = 0; i < count_; ++i) {
    const Particle& p = particles[i];
    if (p.cell >= 0) sorted[start[p.cell] + rank[i]] = p;  // stable: ranks follow the input order
  }
}

void ParticleGrid::resample_initialise_estimate(const MeasurementGrid& measurement) {
  const int n_c = config_.particles_per_cell;
  const auto per_cell_max = 2 * static_cast<std::size_t>(n_c);
  const GridGeometry& g = config_.grid;
  const auto cells = static_cast<std::size_t>(g.cell_count());
  const float cell_size = static_cast<float>(g.cell_size_m);
  const bool check_view = config_.use_visibility;
  const float init_min_p = static_cast<float>(config_.init_min_p_occupied);
  // Only the cells that held particles last cycle have estimates to clear.
  for (const std::uint32_t ci : estimated_cells_) estimates_.clear_cell(ci);
  estimated_cells_.clear();
  reserve_elements(population_, stats_.predicted + per_cell_max);
  // The resampling draws of the whole cycle, one 32-bit word per particle at most (SIMD lanes).
  const std::size_t draws = std::min(stats_.predicted, static_cast<std::size_t>(n_c) * cells);
  resample_words_.resize(RngLanes::padded(draws / 2 + 1));
  lanes_.fill(resample_words_.data(), resample_words_.size());
  BufferedUniform32 uniform{resample_words_.data()};
  std::size_t n_out = 0;
  for (const std::uint32_t ci : active_cells_) {
    const std::uint32_t start = cell_start_[ci];
    int count = static_cast<int>(cell_start_[ci + 1] - start);
    const bool seedable = measurement.occupied[ci] && weights_.p_occupied[ci] >= init_min_p &&
                          (!check_view || weights_.observable[ci]);
    if (count == 0 && !seedable) continue;  // nothing here: the estimates stay cleared
    if (population_.size() < n_out + per_cell_max) reserve_elements(population_, n_out + per_cell_max);
    const std::size_t begin_out = n_out;
    if (count > 0) {
      Particle* in = sorted_.data() + start;
      if (count > n_c) {  // administrative removal: drift brought more than N_C particles here
        choose_random_subset(in, count, n_c, rng_);
        stats_.over_capacity += static_cast<std::size_t>(count - n_c);
        count = n_c;
      }
      Particle* out = population_.data() + n_out;
      int written = resample_run(in, count, weights_.w_occupied[ci], weights_.w_free[ci], n_c, uniform, out);
      if (written > n_c) {  // chance duplications overshot N_C
        choose_random_subset(out, written, n_c, rng_);
        stats_.over_capacity += static_cast<std::size_t>(written - n_c);
        written = n_c;
      }
      n_out += static_cast<std::size_t>(written);
      stats_.resampled += static_cast<std::size_t>(written);
    }
    // Continuous initialisation (section VII): a measured obstacle cell with a high p(m|occ)
    // and no particles gets a few, at random positions in the cell and random velocities.
    const bool initialise = n_out == begin_out && seedable;
    if (initialise) {
      const auto row = static_cast<int>(ci) / g.cols, col = static_cast<int>(ci) % g.cols;
      const float x0 = static_cast<float>(g.x_min_m) + static_cast<float>(col) * cell_size;
      const float z0 = static_cast<float>(g.z_min_m) + static_cast<float>(row) * cell_size;
      for (int k = 0; k < config_.init_particles_per_cell; ++k) {
        Particle& p = population_[n_out++];
        p.x_m = x0 + cell_size * rng_.uniform01();
        p.z_m = z0 + cell_size * rng_.uniform01();
        p.vx_mps = rng_.uniform(static_cast<float>(config_.init_vx_min_mps), static_cast<float>(config_.init_vx_max_mps));
        p.vz_mps = rng_.uniform(static_cast<float>(config_.init_vz_min_mps), static_cast<float>(config_.init_vz_max_mps));
        p.age = 0;
      }
      stats_.initialised += static_cast<std::size_t>(config_.init_particles_per_cell);
    }
    estimate_cell(ci, population_.data() + begin_out, static_cast<int>(n_out - begin_out), !initialise);
    estimated_cells_.push_back(static_cast<std::uint32_t>(ci));
  }
  count_ = n_out;
  stats_.total = n_out;
}

// Also sets the particles' cell and, for resampled ones (age_them), ages them by one cycle.
void ParticleGrid::estimate_cell(std::size_t i, Particle* begin, int count, bool age_them) {
  CellEstimates& e = estimates_;
  e.occupancy[i] = std::min(1.0f, static_cast<float>(count) / static_cast<float>(config_.particles_per_cell));  // eq. 1
  e.particles[i] = static_cast<std::uint16_t>(count);
  const bool occupied = e.occupancy[i] >= config_.occupied_threshold;
  e.label[i] = occupied ? SpeedLabel::kStatic : SpeedLabel::kFree;
  // Eq. 2, with the journal's refinement: only particles that survived a few cycles vote.
  // Sums are taken about the first particle's velocity so that single precision stays exact enough.
  const std::uint32_t min_age = config_.use_particle_age ? static_cast<std::uint32_t>(config_.min_particle_age) : 0u;
  const std::int32_t cell = static_cast<std::int32_t>(i);
  const float ref_x = count > 0 ? begin[0].vx_mps : 0.0f, ref_z = count > 0 ? begin[0].vz_mps : 0.0f;
  // Two sets of sums (even and odd particles), so that consecutive additions do not wait on
  // each other; branch-free: non-voters add zeros.
  struct Sums {
    float x = 0, z = 0, xx = 0, zz = 0, xz = 0, votes = 0;
  } even, odd;
  auto add = [&](Particle& p, Sums& s) {
    p.age += age_them && p.age < std::numeric_limits<std::uint32_t>::max() ? 1u : 0u;
    p.cell = cell;
    const float vote = p.age >= min_age ? 1.0f : 0.0f;
    const float dx = (p.vx_mps - ref_x) * vote, dz = (p.vz_mps - ref_z) * vote;
    s.x += dx;
    s.z += dz;
    s.xx += dx * dx;
    s.zz += dz * dz;
    s.xz += dx * dz;
    s.votes += vote;
  };
  int k = 0;
  for (; k + 1 < count; k += 2) {
    add(begin[k], even);
    add(begin[k + 1], odd);
  }
  if (k < count) add(begin[k], even);
  const float votes = even.votes + odd.votes;
  const int n = static_cast<int>(votes);
  if (n < config_.min_particles_for_velocity) return;  // no speed yet: cleared, labelled static if occupied
  const float inv_n = 1.0f / votes;
  const float mean_dx = (even.x + odd.x) * inv_n, mean_dz = (even.z + odd.z) * inv_n;
  const float mean_x = ref_x + mean_dx, mean_z = ref_z + mean_dz;
  const float var_x = std::max(0.0f, (even.xx + odd.xx) * inv_n - mean_dx * mean_dx);
  const float var_z = std::max(0.0f, (even.zz + odd.zz) * inv_n - mean_dz * mean_dz);
  e.vx[i] = mean_x;
  e.vz[i] = mean_z;
  e.var_vx[i] = var_x;
  e.var_vz[i] = var_z;
  e.cov_vxvz[i] = (even.xz + odd.xz) * inv_n - mean_dx * mean_dz;
  e.has_velocity[i] = 1;
  // Static when both components are below k standard deviations of the cell's particles.
  const float k_sigma = static_cast<float>(config_.dynamic_sigma_factor);
  const bool significant = std::abs(mean_x) >= k_sigma * std::sqrt(var_x) || std::abs(mean_z) >= k_sigma * std::sqrt(var_z);
  const float min_speed = static_cast<float>(config_.min_dynamic_speed_mps);
  const bool fast_enough = mean_x * mean_x + mean_z * mean_z >= min_speed * min_speed;
  e.dynamic[i] = occupied && significant && fast_enough ? 1 : 0;
  if (!e.dynamic[i]) return;
  if (std::abs(mean_x) > std::abs(mean_z)) {
    e.label[i] = SpeedLabel::kLateral;
  } else {
    e.label[i] = mean_z < 0.0f ? SpeedLabel::kIncoming : SpeedLabel::kOutgoing;
  }
}

}  // namespace pgt::grid
