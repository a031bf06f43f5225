#include "tracker/grid/particle_grid.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstring>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace pgt::grid {
namespace {

// Moves a uniformly chosen subset of k of the n particles, and their births when given, to the
// front (partial Fisher-Yates).
template <typename T>
void choose_random_subset(T* particles, std::uint32_t* births, int n, int k, Rng& rng) {
  for (int i = 0; i < k; ++i) {
    const int j = i + static_cast<int>(rng.below(static_cast<std::uint32_t>(n - i)));
    std::swap(particles[i], particles[j]);
    if (births != nullptr) std::swap(births[i], births[j]);
  }
}

void check_odometry(const Odometry& odo) {
  if (!std::isfinite(odo.speed_mps)) throw std::invalid_argument("odometry.speed_mps is not finite");
  if (!std::isfinite(odo.yaw_rate_rps)) throw std::invalid_argument("odometry.yaw_rate_rps is not finite");
  if (!std::isfinite(odo.dt_s) || odo.dt_s <= 0.0)
    throw std::invalid_argument("odometry.dt_s must be a positive number, got " + std::to_string(odo.dt_s));
}

// Clang refuses the eight-lane vector arguments of predict_lanes<Lanes8> in a function without AVX
// (an ABI check that GCC does not make), so clang builds (scripts/sanitize.sh, the fuzz targets)
// take the portable path, which gives the same particles bit for bit.
#if defined(__x86_64__) && !defined(__clang__)
#define PGT_AVX2_PREDICTION 1
#else
#define PGT_AVX2_PREDICTION 0
#endif

// GCC/Clang vector extension (the code needs GCC or Clang): a particle's (x, z, vx, vz) in one
// SIMD register.
typedef float Float4 __attribute__((vector_size(4 * sizeof(float))));
static_assert(offsetof(Particle, vz_mps) == 3 * sizeof(float), "x, z, vx, vz are consecutive");

// The reads through the sort's indices jump between a few runs of the population: prefetched
// this far ahead (source_ has as many entries more, and is visited in order).
constexpr std::size_t kPrefetchAhead = 96;

// Grows a buffer geometrically to hold at least n elements; never shrinks it.
template <typename T>
void grow(std::vector<T>& buffer, std::size_t n) {
  if (buffer.size() < n) buffer.resize(std::max(n, buffer.size() + buffer.size() / 2));
}

// One cycle's prediction constants (eq. 3-8; see ParticleGrid::predict).
struct PredictionStep {
  float c = 1, s = 0, tx = 0, tz = 0;     // the ego's rigid motion since the last frame
  float dt = 0, sigma_position = 0, sigma_velocity = 0;
  float x_min = 0, z_min = 0, inv_cell = 0, cols = 0, rows = 0;
  int grid_cols = 0;
  std::uint32_t outside_slot = 0;         // the count slot of the particles outside the grid
  const NormalSlices* normals = nullptr;  // normal_slices()
};

// A particle's predicted state and its continuous cell coordinates, one particle per lane of V.
template <typename V>
struct PredictedLanes {
  V x, z, vx, vz;      // m, m/s
  V col_f, row_f;      // cells from the grid's corner
};

// Eq. 3-8 on the lanes of V, n0..n3 the four standard normal draws of each particle: V is float
// for one particle (the portable path) or eight floats (a GCC vector type, whose operators are the
// element-wise instructions of the caller's target: the AVX2 path). The same operations in the
// same order on every path, with no fused multiply-add (-ffp-contract=off), so the same bits.
template <typename V>
__attribute__((always_inline)) inline PredictedLanes<V> predict_lanes(const PredictionStep& k, V x, V z, V vx, V vz,
                                                                       V n0, V n1, V n2, V n3) {
  // Ego-motion compensation (eq. 3-7): rigid motion of position and velocity into the new frame.
  const V dx = x - k.tx, dz = z - k.tz;
  const V x_n = k.c * dx + k.s * dz, z_n = -k.s * dx + k.c * dz;
  const V vx_n = k.c * vx + k.s * vz, vz_n = -k.s * vx + k.c * vz;
  // Eq. 8: constant-velocity drift plus Gaussian diffusion with covariance Q.
  PredictedLanes<V> out;
  out.x = (x_n + k.dt * vx_n) + k.sigma_position * n0;
  out.z = (z_n + k.dt * vz_n) + k.sigma_position * n1;
  out.vx = vx_n + k.sigma_velocity * n2;
  out.vz = vz_n + k.sigma_velocity * n3;
  out.col_f = (out.x - k.x_min) * k.inv_cell;
  out.row_f = (out.z - k.z_min) * k.inv_cell;
  return out;
}

// The portable path: eq. 3-8 for one particle, whose random word is bits (four normal draws, 16
// bits each, as Rng::normal4); returns its count slot: its cell, or the outside slot outside the
// grid (administrative removal).
inline std::uint32_t predict_one(const PredictionStep& k, Particle& p, std::uint64_t bits) {
  const NormalSlices& t = *k.normals;
  const PredictedLanes<float> next = predict_lanes<float>(
      k, p.x_m, p.z_m, p.vx_mps, p.vz_mps, normal_from_bits(t, static_cast<std::uint32_t>(bits)),
      normal_from_bits(t, static_cast<std::uint32_t>(bits >> 16)), normal_from_bits(t, static_cast<std::uint32_t>(bits >> 32)),
      normal_from_bits(t, static_cast<std::uint32_t>(bits >> 48)));
  p = {next.x, next.z, next.vx, next.vz};
  const bool inside = next.col_f >= 0.0f && next.row_f >= 0.0f && next.col_f < k.cols && next.row_f < k.rows;
  // (Converted only when inside: a float out of int's range does not convert.)
  return inside ? static_cast<std::uint32_t>(static_cast<int>(next.row_f) * k.grid_cols + static_cast<int>(next.col_f))
                : k.outside_slot;
}

#if PGT_AVX2_PREDICTION
typedef float Lanes8 __attribute__((vector_size(8 * sizeof(float))));  // an __m256

static_assert(kNormalEntries == 32, "normal_avx2 holds each normal table in four eight-lane registers");

// normal_from_bits on the low 16 bits of eight 32-bit lanes: the 32-entry tables' entries by
// permutes of eight-entry registers (by the slice's low 3 bits) and selects by its bits 3 and 4
// (moved to the sign bit, which blendv reads); the same operations as normal_from_bits.
__attribute__((target("avx2"), always_inline)) inline __m256 entry_avx2(const float* table, __m256i slice) {
  __m256 eighths[4];
  for (int j = 0; j < 4; ++j) eighths[j] = _mm256_permutevar8x32_ps(_mm256_load_ps(table + 8 * j), slice);
  const __m256 bit3 = _mm256_castsi256_ps(_mm256_slli_epi32(slice, 28)), bit4 = _mm256_castsi256_ps(_mm256_slli_epi32(slice, 27));
  return _mm256_blendv_ps(_mm256_blendv_ps(eighths[0], eighths[1], bit3), _mm256_blendv_ps(eighths[2], eighths[3], bit3), bit4);
}
__attribute__((target("avx2"), always_inline)) inline __m256 normal_avx2(const NormalSlices& t, __m256i bits) {
  const __m256i upper = _mm256_srai_epi32(_mm256_slli_epi32(bits, 16), 31);  // all ones for bit 15
  const __m256i field = _mm256_and_si256(_mm256_xor_si256(bits, upper), _mm256_set1_epi32(0x7FFF));
  const __m256i slice = _mm256_srli_epi32(field, kNormalPointBits);
  const __m256 point = _mm256_cvtepi32_ps(_mm256_and_si256(field, _mm256_set1_epi32((1 << kNormalPointBits) - 1)));
  const __m256 v = _mm256_add_ps(entry_avx2(t.base, slice), _mm256_mul_ps(entry_avx2(t.step, slice), point));
  return _mm256_xor_ps(v, _mm256_castsi256_ps(_mm256_slli_epi32(upper, 31)));  // negated in the upper half
}

// predict_one for eight consecutive particles in AVX2 registers: predict_lanes on eight lanes, with
// the normal draws of normal_avx2, so the same bits as predict_one.
__attribute__((target("avx2"))) void predict_eight_avx2(const PredictionStep& k, Particle* p,
                                                        const std::uint64_t* words, std::uint32_t* slots) {
  // Particles j and j + 4 share a register; a 4x4 transpose per 128-bit half gives x, z, vx, vz
  // of particles 0..7 in lanes 0..7.
  const __m256 r0 = _mm256_set_m128(_mm_load_ps(&p[4].x_m), _mm_load_ps(&p[0].x_m));
  const __m256 r1 = _mm256_set_m128(_mm_load_ps(&p[5].x_m), _mm_load_ps(&p[1].x_m));
  const __m256 r2 = _mm256_set_m128(_mm_load_ps(&p[6].x_m), _mm_load_ps(&p[2].x_m));
  const __m256 r3 = _mm256_set_m128(_mm_load_ps(&p[7].x_m), _mm_load_ps(&p[3].x_m));
  const __m256 t0 = _mm256_unpacklo_ps(r0, r1), t1 = _mm256_unpackhi_ps(r0, r1);
  const __m256 t2 = _mm256_unpacklo_ps(r2, r3), t3 = _mm256_unpackhi_ps(r2, r3);
  const __m256 x = _mm256_shuffle_ps(t0, t2, 0x44), z = _mm256_shuffle_ps(t0, t2, 0xEE);
  const __m256 vx = _mm256_shuffle_ps(t1, t3, 0x44), vz = _mm256_shuffle_ps(t1, t3, 0xEE);
  // The low and high 32 bits of the eight random words, in particle order; then the four 16-bit
  // fields of each (bits 0, 16, 32 and 48 of its word), the normal draws of normal_from_bits.
  const __m256i even_odd = _mm256_setr_epi32(0, 2, 4, 6, 1, 3, 5, 7);
  const __m256i a = _mm256_permutevar8x32_epi32(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(words)), even_odd);
  const __m256i b = _mm256_permutevar8x32_epi32(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(words + 4)), even_odd);
  const __m256i low = _mm256_permute2x128_si256(a, b, 0x20), high = _mm256_permute2x128_si256(a, b, 0x31);
  const NormalSlices& t = *k.normals;
  const __m256 n0 = normal_avx2(t, low), n1 = normal_avx2(t, _mm256_srli_epi32(low, 16));
  const __m256 n2 = normal_avx2(t, high), n3 = normal_avx2(t, _mm256_srli_epi32(high, 16));
  const PredictedLanes<Lanes8> next = predict_lanes<Lanes8>(k, x, z, vx, vz, n0, n1, n2, n3);
  const __m256 x_p = next.x, z_p = next.z, vx_p = next.vx, vz_p = next.vz;
  const __m256 col_f = next.col_f, row_f = next.row_f;
  // Count slots: the cell inside the grid (converted only there), the outside slot elsewhere.
  const __m256 zero = _mm256_setzero_ps();
  const __m256 inside = _mm256_and_ps(
      _mm256_and_ps(_mm256_cmp_ps(col_f, zero, _CMP_GE_OQ), _mm256_cmp_ps(row_f, zero, _CMP_GE_OQ)),
      _mm256_and_ps(_mm256_cmp_ps(col_f, _mm256_set1_ps(k.cols), _CMP_LT_OQ),
                    _mm256_cmp_ps(row_f, _mm256_set1_ps(k.rows), _CMP_LT_OQ)));
  const __m256i col_i = _mm256_cvttps_epi32(_mm256_and_ps(col_f, inside));
  const __m256i row_i = _mm256_cvttps_epi32(_mm256_and_ps(row_f, inside));
  const __m256i cell = _mm256_add_epi32(_mm256_mullo_epi32(row_i, _mm256_set1_epi32(k.grid_cols)), col_i);
  const __m256i outside = _mm256_set1_epi32(static_cast<int>(k.outside_slot));
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(slots), _mm256_blendv_epi8(outside, cell, _mm256_castps_si256(inside)));
  // Back to (x, z, vx, vz) per particle.
  const __m256 u0 = _mm256_unpacklo_ps(x_p, z_p), u1 = _mm256_unpackhi_ps(x_p, z_p);
  const __m256 u2 = _mm256_unpacklo_ps(vx_p, vz_p), u3 = _mm256_unpackhi_ps(vx_p, vz_p);
  const __m256 q[4] = {_mm256_shuffle_ps(u0, u2, 0x44), _mm256_shuffle_ps(u0, u2, 0xEE),
                       _mm256_shuffle_ps(u1, u3, 0x44), _mm256_shuffle_ps(u1, u3, 0xEE)};
  for (int j = 0; j < 4; ++j) {
    _mm_store_ps(&p[j].x_m, _mm256_castps256_ps128(q[j]));
    _mm_store_ps(&p[j + 4].x_m, _mm256_extractf128_ps(q[j], 1));
  }
}
#endif

std::atomic<PredictionPath> forced_prediction_path{PredictionPath::kFastest};

bool cpu_has(PredictionPath path) {
#if PGT_AVX2_PREDICTION
  static const bool has_avx2 = __builtin_cpu_supports("avx2");
  if (path == PredictionPath::kAvx2) return has_avx2;
#endif
  return path == PredictionPath::kPortable;
}

// The path the prediction takes: the forced one where the CPU has it, else the fastest it has.
PredictionPath prediction_path() {
  const PredictionPath forced = forced_prediction_path.load(std::memory_order_relaxed);
  if (forced != PredictionPath::kFastest && cpu_has(forced)) return forced;
  return cpu_has(PredictionPath::kAvx2) ? PredictionPath::kAvx2 : PredictionPath::kPortable;
}

// A draw of probability p from a 32-bit uniform word u: u < threshold(p), so P = threshold / 2^32,
// within 2^-32 of p.
std::uint64_t bernoulli_threshold(double p) {
  if (p <= 0.0) return 0;
  if (p >= 1.0) return std::uint64_t{1} << 32;
  return static_cast<std::uint64_t>(p * 4294967296.0);
}

// The algorithm Resample for one cell; next() gives the 32-bit uniform words, one per particle
// when f_C != 1 (see resample_cell), and copy(k, i) writes particle i as output k. Both the public
// resample_cell and the tracking cycle use it. resample_with_factor is its loop for a given f_C
// (the third model's births choose f_C themselves).
template <typename Uniform32, typename Copy>
int resample_with_factor(int n_oc, double f_c, Uniform32&& next, Copy&& copy) {
  int written = 0;
  if (f_c > 1.0) {  // duplication: Int(f_C) certain copies (the particle itself among them) ...
    const int f_n = static_cast<int>(f_c);
    const std::uint64_t extra = bernoulli_threshold(f_c - f_n);  // ... and one more with probability Frac(f_C)
    if (f_n == 1) {  // the usual case, one or two copies: both written, the count says which stay
      for (int i = 0; i < n_oc; ++i) {
        copy(written, i);
        copy(written + 1, i);
        written += next() < extra ? 2 : 1;
      }
    } else {
      for (int i = 0; i < n_oc; ++i) {
        const int copies = f_n + (next() < extra ? 1 : 0);
        for (int k = 0; k < copies; ++k) copy(written++, i);
      }
    }
  } else if (f_c < 1.0) {  // removal with probability 1 - f_C
    const std::uint64_t keep = bernoulli_threshold(f_c);
    for (int i = 0; i < n_oc; ++i) {
      copy(written, i);
      written += next() < keep ? 1 : 0;
    }
  } else {
    for (int i = 0; i < n_oc; ++i) copy(i, i);
    written = n_oc;
  }
  return written;
}

// f_C from eq. 13, then the loop.
template <typename Uniform32, typename Copy>
int resample_run(int n_oc, float w_occupied, float w_free, int particles_per_cell, Uniform32&& next, Copy&& copy) {
  // f_C = N_RC / N_OC with N_RC = P_OC N_C and P_OC of eq. 13, in one division:
  // f_C = w_occ N_C / (w_occ N_OC + w_free (N_C - N_OC)); without weight P_OC = N_OC / N_C, f_C = 1.
  const double occ = static_cast<double>(w_occupied) * n_oc;
  const double all = occ + static_cast<double>(w_free) * (particles_per_cell - n_oc);
  const double f_c = all > 0.0 ? static_cast<double>(w_occupied) * particles_per_cell / all : 1.0;
  return resample_with_factor(n_oc, f_c, next, copy);
}

// Two 32-bit uniform words from each 64-bit word of the SIMD lanes, drawn a chunk at a time when
// needed (cells without information, f_C = 1, draw none: most of the particles in a scene).
class BufferedUniform32 {
 public:
  explicit BufferedUniform32(RngLanes& lanes) : lanes_(lanes) {}
  std::uint64_t operator()() {
    if (next_ == 2 * kWords) {
      lanes_.fill(words_, kWords);
      next_ = 0;
    }
    const std::size_t k = next_++;
    return (words_[k >> 1] >> ((k & 1) * 32)) & 0xffffffffu;
  }

 private:
  static constexpr std::size_t kWords = 256;  // a multiple of RngLanes::kLanes
  RngLanes& lanes_;
  alignas(64) std::uint64_t words_[kWords];
  std::size_t next_ = 2 * kWords;
};

}  // namespace

void force_prediction_path(PredictionPath path) { forced_prediction_path.store(path, std::memory_order_relaxed); }
bool prediction_path_available(PredictionPath path) { return path == PredictionPath::kFastest || cpu_has(path); }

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
  return resample_run(n_oc, w_occupied, w_free, particles_per_cell, next, [&](int k, int i) { out[k] = particles[i]; });
}

ParticleGrid::ParticleGrid(const TrackerConfig& config, Rng& rng)
    : config_(config), model_(config), rng_(rng), lanes_(rng_) {
  estimates_.resize(config.grid);
  estimate_stamp_.assign(static_cast<std::size_t>(config.grid.cell_count()), 0);
  cell_start_.assign(static_cast<std::size_t>(config.grid.cell_count()) + 1, 0);
  cell_counts_.assign(static_cast<std::size_t>(config.grid.cell_count()) + 1, 0);
}

void ParticleGrid::set_particles(std::vector<Particle> particles) {
  count_ = particles.size();
  population_ = std::move(particles);
  births_.assign(count_, cycle_);
}

void ParticleGrid::steer(const std::vector<VelocityHint>& hints, double fraction) {
  if (fraction <= 0.0) return;
  for (const VelocityHint& h : hints) {
    // The covariance's Cholesky factor (a degenerate one draws along what it has).
    const double l11 = std::sqrt(std::max(0.0, h.var_vx));
    const double l21 = l11 > 0 ? h.cov_vxvz / l11 : 0.0;
    const double l22 = std::sqrt(std::max(0.0, h.var_vz - l21 * l21));
    const double ca = std::cos(h.axis_rad), sa = std::sin(h.axis_rad);
    const double reach = std::hypot(h.half_length_m, h.half_width_m);
    for (std::size_t i = 0; i < count_; ++i) {
      Particle& p = population_[i];
      const double dx = p.x_m - h.x_m, dz = p.z_m - h.z_m;
      if (std::abs(dx) > reach || std::abs(dz) > reach) continue;
      if (std::abs(dx * ca + dz * sa) > h.half_length_m || std::abs(-dx * sa + dz * ca) > h.half_width_m) continue;
      if (rng_.uniform01() >= fraction) continue;
      const std::array<float, 4> n = rng_.normal4();
      p.vx_mps = static_cast<float>(h.vx_mps + l11 * n[0]);
      p.vz_mps = static_cast<float>(h.vz_mps + l21 * n[0] + l22 * n[1]);
    }
  }
}

const CellEstimates& ParticleGrid::step(const MeasurementGrid& measurement, const Odometry& odometry) {
  check_odometry(odometry);
  stats_ = {};
  dt_s_ = odometry.dt_s;
  ego_speed_mps_ = odometry.speed_mps;
  using Clock = std::chrono::steady_clock;
  auto ms = [](Clock::time_point from, Clock::time_point to) {
    return std::chrono::duration<double, std::milli>(to - from).count();
  };
  const Clock::time_point t0 = Clock::now();
  predict(odometry);  // eq. 3-8, removal outside the grid
  const Clock::time_point t1 = Clock::now();
  sort_by_cell(measurement);
  const Clock::time_point t2 = Clock::now();
  // Eq. 15-19 and the journal's cues; weights only where particles are or may be created.
  model_.compute(measurement, weights_, cell_start_.data());
  const Clock::time_point t3 = Clock::now();
  resample_and_initialise(measurement);  // eq. 9-14, Resample, section VII
  estimate_cells();                      // eq. 1-2
  const Clock::time_point t4 = Clock::now();
  stats_.predict_ms = ms(t0, t1);
  stats_.sort_ms = ms(t1, t2);
  stats_.weights_ms = ms(t2, t3);
  stats_.resample_ms = ms(t3, t4);
  return estimates_;
}

void ParticleGrid::predict(const Odometry& odometry) {
  const RigidMotion2 motion = ego_motion(odometry);
  const GridGeometry& g = config_.grid;
  PredictionStep step;
  step.dt = static_cast<float>(odometry.dt_s);
  step.sigma_position = static_cast<float>(config_.position_diffusion_m_per_sqrt_s * std::sqrt(odometry.dt_s));
  step.sigma_velocity = static_cast<float>(config_.velocity_diffusion_mps_per_sqrt_s * std::sqrt(odometry.dt_s));
  step.c = static_cast<float>(motion.cos_psi);
  step.s = static_cast<float>(motion.sin_psi);
  step.tx = static_cast<float>(motion.tx_m);
  step.tz = static_cast<float>(motion.tz_m);
  step.x_min = static_cast<float>(g.x_min_m);
  step.z_min = static_cast<float>(g.z_min_m);
  step.inv_cell = static_cast<float>(1.0 / g.cell_size_m);
  step.cols = static_cast<float>(g.cols);
  step.rows = static_cast<float>(g.rows);
  step.grid_cols = g.cols;
  step.normals = &normal_slices();
  const auto cells = static_cast<std::uint32_t>(g.cell_count());
  step.outside_slot = cells;
  // counts[c] is cell c's count; counts[cells] collects the particles that left the grid.
  std::fill(cell_counts_.begin(), cell_counts_.end(), 0u);
  std::uint32_t* counts = cell_counts_.data();
  grow(rank_, count_);
  grow(slot_, count_);
  std::uint32_t* rank = rank_.data();
  std::uint32_t* slot = slot_.data();
  Particle* particles = population_.data();
  const PredictionPath path = prediction_path();
  // Random words for a block of particles first (SIMD lanes), then the transform of the block.
  constexpr std::size_t kBlock = 256;
  alignas(64) std::uint64_t words[kBlock];
  for (std::size_t b = 0; b < count_; b += kBlock) {
    const std::size_t n = std::min(kBlock, count_ - b);
    lanes_.fill(words, RngLanes::padded(n));
    Particle* block = particles + b;
    std::uint32_t* slots = slot + b;  // each particle's count slot: its cell, or cells outside
    std::size_t i = 0;
#if PGT_AVX2_PREDICTION
    if (path == PredictionPath::kAvx2)
      for (; i + 8 <= n; i += 8) predict_eight_avx2(step, block + i, words + i, slots + i);
#else
    (void)path;
#endif
    for (; i < n; ++i) slots[i] = predict_one(step, block[i], words[i]);
    // The particle's rank among its cell's particles: where the sort puts it, with no
    // dependency from one particle to the next there.
    for (std::size_t k = 0; k < n; ++k) rank[b + k] = counts[slots[k]]++;
  }
  if (config_.along_track_diffusion_mps_per_sqrt_s > 0.0) diffuse_along_track(odometry.dt_s);
  const std::size_t kept = count_ - counts[cells];
  stats_.predicted = kept;
  stats_.left_grid = count_ - kept;
}

void ParticleGrid::diffuse_along_track(double dt_s) {
  // Third model: extra velocity diffusion along each particle's own direction of motion, weighted
  // by |v|^2 / (|v|^2 + v0^2) with v0 = 2 m/s (tracker_config.h). Positions are not touched, so
  // the cells (slots) of the prediction stay valid.
  const float sigma = static_cast<float>(config_.along_track_diffusion_mps_per_sqrt_s * std::sqrt(dt_s));
  constexpr float kWalkingSpeedSq = 4.0f;  // (2 m/s)^2
  const NormalSlices& t = normal_slices();
  constexpr std::size_t kBlock = 256;
  alignas(64) std::uint64_t words[kBlock];
  Particle* particles = population_.data();
  for (std::size_t b = 0; b < count_; b += kBlock) {
    const std::size_t n = std::min(kBlock, count_ - b);
    lanes_.fill(words, RngLanes::padded(n));
    for (std::size_t i = 0; i < n; ++i) {
      Particle& p = particles[b + i];
      const float speed_sq = p.vx_mps * p.vx_mps + p.vz_mps * p.vz_mps;
      if (speed_sq <= 0.0f) continue;
      // sigma * |v|^2 / (|v|^2 + v0^2) along the unit vector v / |v|.
      const float scale = sigma * normal_from_bits(t, static_cast<std::uint32_t>(words[i])) * std::sqrt(speed_sq) /
                          (speed_sq + kWalkingSpeedSq);
      p.vx_mps += scale * p.vx_mps;
      p.vz_mps += scale * p.vz_mps;
    }
  }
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
  grow(source_, stats_.predicted + kPrefetchAhead);
  std::uint32_t* source = source_.data();
  std::fill_n(source + stats_.predicted, kPrefetchAhead, 0u);  // (prefetched past the end)
  const std::uint32_t* start = cell_start_.data();
  const std::uint32_t* rank = rank_.data();
  const std::uint32_t* slot = slot_.data();
  const auto outside = static_cast<std::uint32_t>(cells);
  // Four bytes per particle, into an array a quarter the particles' size; the particles themselves
  // move once, in resampling, read through these indices and written in order.
  for (std::size_t i = 0; i < count_; ++i)
    if (slot[i] != outside) source[start[slot[i]] + rank[i]] = static_cast<std::uint32_t>(i);  // stable
}

namespace {

// Eq. 2's sums over a cell's voting particles: their velocities less a reference velocity (the
// cell's first predicted particle's, or its first new one's, so that single precision stays exact
// enough), (dx, dz, dx, dz) and (dx², dz², dx dz, dz dx) as 4-lane vectors, in two sets (even and
// odd particles) so that consecutive additions do not wait on each other.
struct VelocitySums {
  struct Set {
    Float4 linear = {}, quadratic = {};
    float votes = 0;
  } even, odd;
  Float4 ref = {};  // (vx, vz, vx, vz), m/s
};

// The sums over the n particles p[0..n) with their births, about the reference velocity (ref_vx,
// ref_vz): only those at least min_age cycles old in this cycle vote (the journal's age rule for
// eq. 2). Branch-free: a non-voter adds zeros.
VelocitySums sum_voting_velocities(const Particle* p, const std::uint32_t* births, int n, std::uint32_t cycle,
                                   std::uint32_t min_age, float ref_vx, float ref_vz) {
  VelocitySums sums;
  const Float4 ref = {ref_vx, ref_vz, ref_vx, ref_vz};
  sums.ref = ref;
  auto add = [&](int k, VelocitySums::Set& set) {
    const float vote = cycle - births[k] >= min_age ? 1.0f : 0.0f;
    Float4 state;
    std::memcpy(&state, &p[k].x_m, sizeof state);
    const Float4 d = (__builtin_shufflevector(state, state, 2, 3, 2, 3) - ref) * vote;
    set.linear += d;
    set.quadratic += d * __builtin_shufflevector(d, d, 0, 1, 1, 0);
    set.votes += vote;
  };
  int k = 0;
  for (; k + 1 < n; k += 2) {
    add(k, sums.even);
    add(k + 1, sums.odd);
  }
  if (k < n) add(k, sums.even);
  return sums;
}

// Prefetches the particle and birth that the copy kPrefetchAhead entries after index will read.
inline void prefetch_ahead(const Particle* population, const std::uint32_t* births, const std::uint32_t* index) {
  __builtin_prefetch(population + index[kPrefetchAhead]);
  __builtin_prefetch(births + index[kPrefetchAhead]);
}

// The next population's buffers, where one cell's particles and their births are written.
struct CellOutput {
  Particle* particles;
  std::uint32_t* births;
};

// The algorithm Resample (section V.B, eq. 11-14) for one cell's n predicted particles,
// population[in[k]] for k < n (at most N_C, after the administrative removal), into out; copies
// inherit their birth. Returns how many were written, at most N_C: chance duplications beyond
// N_C are removed at random (administrative removal), counted in over_capacity.
int resample(const Particle* population, const std::uint32_t* births, const std::uint32_t* in, int n, float w_occupied,
             float w_free, int particles_per_cell, BufferedUniform32& uniform, Rng& rng, CellOutput out,
             std::size_t& over_capacity) {
  auto copy = [&](int k, int i) {
    prefetch_ahead(population, births, in + i);
    out.particles[k] = population[in[i]];
    out.births[k] = births[in[i]];
  };
  if (w_occupied == w_free) {
    // The usual case, f_C = 1 (no information in the cell, or a posterior equal to N_OC / N_C):
    // every particle is kept once, without a draw.
    for (int i = 0; i < n; ++i) copy(i, i);
    return n;
  }
  int written = resample_run(n, w_occupied, w_free, particles_per_cell, uniform, copy);
  if (written > particles_per_cell) {
    choose_random_subset(out.particles, out.births, written, particles_per_cell, rng);
    over_capacity += static_cast<std::size_t>(written - particles_per_cell);
    written = particles_per_cell;
  }
  return written;
}

// The same for a given f_C (the third model's births), with the same removal beyond N_C.
int resample_by_factor(const Particle* population, const std::uint32_t* births, const std::uint32_t* in, int n,
                       double f_c, int particles_per_cell, BufferedUniform32& uniform, Rng& rng, CellOutput out,
                       std::size_t& over_capacity) {
  auto copy = [&](int k, int i) {
    prefetch_ahead(population, births, in + i);
    out.particles[k] = population[in[i]];
    out.births[k] = births[in[i]];
  };
  int written = resample_with_factor(n, f_c, uniform, copy);
  if (written > particles_per_cell) {
    choose_random_subset(out.particles, out.births, written, particles_per_cell, rng);
    over_capacity += static_cast<std::size_t>(written - particles_per_cell);
    written = particles_per_cell;
  }
  return written;
}

// The third model's split of a measured cell's posterior between its persistent particles and
// births (DOGM, Nuss et al.): the prior occupancy m = N_OC / N_C gains the birth mass
// p_B (1 - m); eq. 13 with that prior gives the posterior P, so N_C P particles, of which the
// share p_B (1 - m) / m_B (m_B = m + p_B (1 - m)) are new. A cell the particles explain (m = 1)
// gets none; an empty one only new ones.
struct BirthSplit {
  double f_c;     // resampling factor of the persistent particles
  double births;  // expected number of new particles
};
BirthSplit split_births(int n_oc, int particles_per_cell, double w_occupied, double w_free, double p_birth) {
  const double m = static_cast<double>(n_oc) / particles_per_cell;
  const double m_b = m + p_birth * (1.0 - m);
  const double occ = w_occupied * m_b, all = occ + w_free * (1.0 - m_b);
  const double total = all > 0.0 ? particles_per_cell * occ / all : 0.0;
  const double births = m_b > 0.0 ? total * (m_b - m) / m_b : 0.0;
  return {n_oc > 0 ? (total - births) / n_oc : 1.0, births};
}

// The third model's births in the cell at (row, col): n new particles at uniform positions in the
// cell, with speeds uniform in [0, birth_speed_max] and uniform headings (every road speed as
// likely as any other, so more density at low speeds, where most of a scene is), age 0.
int give_birth(const TrackerConfig& config, int row, int col, int n, std::uint32_t cycle, Rng& rng, CellOutput out) {
  const GridGeometry& g = config.grid;
  const float cell_size = static_cast<float>(g.cell_size_m);
  const float x0 = static_cast<float>(g.x_min_m) + static_cast<float>(col) * cell_size;
  const float z0 = static_cast<float>(g.z_min_m) + static_cast<float>(row) * cell_size;
  const float speed_max = static_cast<float>(config.birth_speed_max_mps);
  constexpr float kTwoPi = 6.28318530717958647692f;
  for (int k = 0; k < n; ++k) {
    Particle& p = out.particles[k];
    p.x_m = x0 + cell_size * rng.uniform01();
    p.z_m = z0 + cell_size * rng.uniform01();
    const float speed = speed_max * rng.uniform01(), heading = kTwoPi * rng.uniform01();
    p.vx_mps = speed * std::cos(heading);
    p.vz_mps = speed * std::sin(heading);
    out.births[k] = cycle;
  }
  return n;
}

// The forward speeds new particles are drawn from this cycle: uniform in [vz_min, vz_max], plus
// `shift` for each particle with probability 1/2 when shift != 0 (init_vz_around_ego).
// With `added` != 0, as many particles again as the fixed range gets (up to N_C in all), in that
// range shifted by `added`.
struct InitSpeeds {
  float vx_min, vx_max, vz_min, vz_max, shift = 0, added = 0;
};
InitSpeeds init_speeds(const TrackerConfig& config, double ego_speed_mps) {
  using Around = TrackerConfig::InitAroundEgo;
  const double v = ego_speed_mps;
  double lo = config.init_vz_min_mps, hi = config.init_vz_max_mps, shift = 0, added = 0;
  if (v != 0.0) {
    switch (config.init_vz_around_ego) {
      case Around::kFixed: break;
      case Around::kSpanEgo: lo += std::min(0.0, v), hi += std::max(0.0, v); break;
      case Around::kSpanBothWays: lo -= std::abs(v), hi += std::abs(v); break;
      case Around::kMixtureEgo: shift = v; break;
      case Around::kAddEgo: added = v; break;
    }
  }
  return {static_cast<float>(config.init_vx_min_mps), static_cast<float>(config.init_vx_max_mps), static_cast<float>(lo),
          static_cast<float>(hi), static_cast<float>(shift), static_cast<float>(added)};
}

// Continuous initialisation (section VII) of the cell at (row, col): init_particles_per_cell new
// particles at uniform positions in the cell and uniform velocities in the ranges of `speeds`,
// born in this cycle (age 0). Returns how many were written.
int initialise(const TrackerConfig& config, const InitSpeeds& speeds, int row, int col, std::uint32_t cycle, Rng& rng,
               CellOutput out) {
  const GridGeometry& g = config.grid;
  const float cell_size = static_cast<float>(g.cell_size_m);
  const float x0 = static_cast<float>(g.x_min_m) + static_cast<float>(col) * cell_size;  // the cell's corner, m
  const float z0 = static_cast<float>(g.z_min_m) + static_cast<float>(row) * cell_size;
  const int fixed = config.init_particles_per_cell;
  const int n = speeds.added != 0.0f ? std::min(2 * fixed, config.particles_per_cell) : fixed;
  for (int k = 0; k < n; ++k) {
    Particle& p = out.particles[k];
    p.x_m = x0 + cell_size * rng.uniform01();
    p.z_m = z0 + cell_size * rng.uniform01();
    p.vx_mps = rng.uniform(speeds.vx_min, speeds.vx_max);
    p.vz_mps = rng.uniform(speeds.vz_min, speeds.vz_max);
    if (speeds.shift != 0.0f && rng.uniform01() < 0.5f) p.vz_mps += speeds.shift;
    if (k >= fixed) p.vz_mps += speeds.added;
    out.births[k] = cycle;
  }
  return n;
}

// Eq. 1 and 2 for cell i from its count and the velocity sums of its voting particles; writes
// every field of the cell.
void estimate_cell(const TrackerConfig& config, std::size_t i, int count, const VelocitySums& sums, CellEstimates& e) {
  e.occupancy[i] = std::min(1.0f, static_cast<float>(count) / static_cast<float>(config.particles_per_cell));  // eq. 1
  e.particles[i] = static_cast<std::uint16_t>(count);
  const bool occupied = e.occupancy[i] >= config.occupied_threshold;
  e.label[i] = occupied ? SpeedLabel::kStatic : SpeedLabel::kFree;
  e.dynamic[i] = 0;
  const float votes = sums.even.votes + sums.odd.votes;
  if (static_cast<int>(votes) < config.min_particles_for_velocity) {  // no speed yet
    e.vx[i] = e.vz[i] = e.var_vx[i] = e.var_vz[i] = e.cov_vxvz[i] = 0.0f;
    e.has_velocity[i] = 0;
    return;
  }
  // Eq. 2: the voters' mean velocity, and their covariance.
  const Float4 sum = sums.even.linear + sums.odd.linear, sum_sq = sums.even.quadratic + sums.odd.quadratic;
  const float inv_n = 1.0f / votes;
  const float mean_dx = sum[0] * inv_n, mean_dz = sum[1] * inv_n;
  const float mean_x = sums.ref[0] + mean_dx, mean_z = sums.ref[1] + mean_dz;
  const float var_x = std::max(0.0f, sum_sq[0] * inv_n - mean_dx * mean_dx);
  const float var_z = std::max(0.0f, sum_sq[1] * inv_n - mean_dz * mean_dz);
  e.vx[i] = mean_x;
  e.vz[i] = mean_z;
  e.var_vx[i] = var_x;
  e.var_vz[i] = var_z;
  e.cov_vxvz[i] = sum_sq[2] * inv_n - mean_dx * mean_dz;
  e.has_velocity[i] = 1;
  // Static when both components are below k standard deviations of the cell's particles.
  const float k_sigma = static_cast<float>(config.dynamic_sigma_factor);
  const bool significant = std::abs(mean_x) >= k_sigma * std::sqrt(var_x) || std::abs(mean_z) >= k_sigma * std::sqrt(var_z);
  const float min_speed = static_cast<float>(config.min_dynamic_speed_mps);
  const bool fast_enough = mean_x * mean_x + mean_z * mean_z >= min_speed * min_speed;
  e.dynamic[i] = occupied && significant && fast_enough ? 1 : 0;
  if (!e.dynamic[i]) return;
  if (std::abs(mean_x) > std::abs(mean_z)) {
    e.label[i] = SpeedLabel::kLateral;
  } else {
    e.label[i] = mean_z < 0.0f ? SpeedLabel::kIncoming : SpeedLabel::kOutgoing;
  }
}

}  // namespace

void ParticleGrid::resample_and_initialise(const MeasurementGrid& measurement) {
  const int n_c = config_.particles_per_cell;
  const auto per_cell_max = 2 * static_cast<std::size_t>(n_c);  // (Resample writes up to 2 N_C)
  const int cols = config_.grid.cols;
  const bool check_view = config_.use_visibility;
  const float init_min_p = static_cast<float>(config_.init_min_p_occupied);
  const bool births_on = config_.birth_probability > 0.0;  // the third model's births and survival
  const double survive = config_.survival_probability;
  const std::uint64_t survival_threshold = bernoulli_threshold(survive);
  const std::uint32_t cycle = ++cycle_;  // this cycle's births; ages are counted from it
  const InitSpeeds speeds = init_speeds(config_, ego_speed_mps_);
  auto reserve_output = [&](std::size_t n) {  // the next population and its births, side by side
    grow(next_population_, n);
    grow(next_births_, next_population_.size());
  };
  reserve_output(stats_.predicted + per_cell_max);
  const Particle* population = population_.data();
  const std::uint32_t* births = births_.data();
  BufferedUniform32 uniform(lanes_);  // the resampling draws
  cell_runs_.clear();
  std::size_t n_out = 0;
  // Cell by cell, in order, so that the next population stays sorted by cell and the scalar
  // draws (rng_) of the removals and the initialisation keep their order.
  for (const std::uint32_t ci : active_cells_) {
    const std::uint32_t start = cell_start_[ci];
    int count = static_cast<int>(cell_start_[ci + 1] - start);
    const bool seedable = measurement.occupied[ci] && weights_.p_occupied[ci] >= init_min_p &&
                          (!check_view || weights_.observable[ci]);
    if (count == 0 && !seedable) continue;  // nothing here: the estimates stay cleared
    reserve_output(n_out + per_cell_max);
    const CellOutput out{next_population_.data() + n_out, next_births_.data() + n_out};
    std::uint32_t* in = source_.data() + start;  // the cell's predicted particles, by index
    const Particle* first = count > 0 ? &population[in[0]] : nullptr;  // (eq. 2's reference velocity)
    // Administrative removal: drift brought more than N_C particles here; N_C of them, at random, stay.
    if (count > n_c) {
      choose_random_subset(in, static_cast<std::uint32_t*>(nullptr), count, n_c, rng_);
      stats_.over_capacity += static_cast<std::size_t>(count - n_c);
      count = n_c;
    }
    const float w_occupied = weights_.w_occupied[ci], w_free = weights_.w_free[ci];
    // Third model: a cell without information keeps each particle with probability p_S.
    if (survive < 1.0 && w_occupied == w_free && count > 0) {
      int kept = 0;
      for (int i = 0; i < count; ++i)
        if (uniform() < survival_threshold) in[kept++] = in[i];
      stats_.not_surviving += static_cast<std::size_t>(count - kept);
      count = kept;
    }
    int written = 0;
    if (births_on && seedable) {
      // Third model: births in proportion to the occupancy the persistent particles do not explain.
      const BirthSplit split = split_births(count, n_c, w_occupied, w_free, config_.birth_probability);
      written = resample_by_factor(population, births, in, count, split.f_c, n_c, uniform, rng_, out, stats_.over_capacity);
      stats_.resampled += static_cast<std::size_t>(written);
      const double whole = std::floor(split.births);
      int n_birth = static_cast<int>(whole) + (rng_.uniform01() < split.births - whole ? 1 : 0);
      n_birth = std::min(n_birth, n_c - written);
      if (n_birth > 0) {
        const CellOutput born{out.particles + written, out.births + written};
        give_birth(config_, static_cast<int>(ci) / cols, static_cast<int>(ci) % cols, n_birth, cycle, rng_, born);
        if (written == 0) first = born.particles;
        written += n_birth;
        stats_.initialised += static_cast<std::size_t>(n_birth);
      }
    } else {
      written = resample(population, births, in, count, w_occupied, w_free, n_c, uniform, rng_, out, stats_.over_capacity);
      stats_.resampled += static_cast<std::size_t>(written);
      // A measured obstacle cell with a high p(m|occ) and no particles gets a few new ones.
      if (written == 0 && seedable) {
        written = initialise(config_, speeds, static_cast<int>(ci) / cols, static_cast<int>(ci) % cols, cycle, rng_, out);
        stats_.initialised += static_cast<std::size_t>(written);
        first = out.particles;
      }
    }
    const float ref_vx = first != nullptr ? first->vx_mps : 0.0f, ref_vz = first != nullptr ? first->vz_mps : 0.0f;
    cell_runs_.push_back({ci, static_cast<std::uint32_t>(n_out), static_cast<std::uint32_t>(written), ref_vx, ref_vz});
    n_out += static_cast<std::size_t>(written);
  }
  std::swap(population_, next_population_);
  std::swap(births_, next_births_);
  count_ = n_out;
  stats_.total = n_out;
}

bool ParticleGrid::stands_out_of_stereo_noise(std::uint32_t cell, double duration_s) const {
  // The least-squares slope of N = T / dt positions with noise sigma has the standard deviation
  // sigma sqrt(12 / N) / T (for N >> 1); sigma along the ray is eq. 15's sigma_z, across it eq.
  // 16's sigma_x, each at least the cell's own quantisation (size / sqrt(12)).
  const GridGeometry& g = config_.grid;
  const double n = std::max(2.0, duration_s / dt_s_);
  const double per_sigma = std::sqrt(12.0 / n) / duration_s;
  const double quantisation = g.cell_size_m / std::sqrt(12.0);
  const double sigma_along = std::max(quantisation, model_.sigma_row(static_cast<int>(cell)) * g.cell_size_m) * per_sigma;
  const double sigma_across = std::max(quantisation, model_.sigma_col(static_cast<int>(cell)) * g.cell_size_m) * per_sigma;
  const int cols = g.cols;
  const double x = g.col_centre_x(static_cast<int>(cell) % cols) - config_.camera_x_m;
  const double z = g.row_centre_z(static_cast<int>(cell) / cols);
  const double range = std::max(1e-6, std::hypot(x, z));
  const double ux = x / range, uz = z / range;  // along the camera's ray
  const double vx = estimates_.vx[cell], vz = estimates_.vz[cell];
  const double along = (vx * ux + vz * uz) / sigma_along, across = (vz * ux - vx * uz) / sigma_across;
  const double k = config_.dynamic_sigma_factor;
  return along * along + across * across >= k * k;
}

void ParticleGrid::estimate_cells() {
  const double resolution_s = config_.dynamic_resolution_s;  // the third model's stereo-noise test
  // Eq. 2 with the journal's refinement: only particles that survived a few cycles vote.
  const std::uint32_t min_age = config_.use_particle_age ? static_cast<std::uint32_t>(config_.min_particle_age) : 0u;
  for (const CellRun& run : cell_runs_) {
    const VelocitySums sums = sum_voting_velocities(population_.data() + run.begin, births_.data() + run.begin,
                                                    static_cast<int>(run.count), cycle_, min_age, run.ref_vx_mps, run.ref_vz_mps);
    estimate_cell(config_, run.cell, static_cast<int>(run.count), sums, estimates_);
    if (resolution_s > 0.0 && estimates_.dynamic[run.cell] && !stands_out_of_stereo_noise(run.cell, resolution_s)) {
      estimates_.dynamic[run.cell] = 0;
      estimates_.label[run.cell] = SpeedLabel::kStatic;
    }
    estimate_stamp_[run.cell] = cycle_;
  }
  // The cells estimated last cycle and not in this one are free now.
  for (const CellRun& run : previous_cell_runs_)
    if (estimate_stamp_[run.cell] != cycle_) estimates_.clear_cell(run.cell);
  std::swap(previous_cell_runs_, cell_runs_);
}

}  // namespace pgt::grid
