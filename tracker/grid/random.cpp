#include "tracker/grid/random.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>

namespace pgt::grid {

namespace {

// splitmix64 spreads any seed (0 included) over a 256-bit state.
std::array<std::uint64_t, 4> splitmix_state(std::uint64_t seed) {
  std::array<std::uint64_t, 4> state{};
  std::uint64_t z = seed;
  for (auto& s : state) {
    z += 0x9e3779b97f4a7c15ULL;
    std::uint64_t x = z;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    s = x ^ (x >> 31);
  }
  return state;
}

constexpr std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

// One xoshiro256** step of every lane per kLanes words; multiplications by 5 and 9 written as
// shifts and adds, which SSE2/AVX2 (no 64-bit multiply) have.
#if defined(__GNUC__)
// GCC/Clang vector extension: element-wise integer operations, lowered to whatever SIMD width the
// function is compiled for, so every clone gives the same words.
typedef std::uint64_t Lanes __attribute__((vector_size(8 * sizeof(std::uint64_t))));
static_assert(RngLanes::kLanes == 8, "Lanes holds eight words");
#endif

template <std::size_t kLanes>
#if defined(__GNUC__)
__attribute__((always_inline))  // into each clone of RngLanes::fill, compiled for its target
#endif
inline void lanes_fill(std::uint64_t (&state)[4][kLanes], std::uint64_t* out, std::size_t n) {
#if defined(__GNUC__)
  Lanes s0, s1, s2, s3;
  std::memcpy(&s0, state[0], sizeof(Lanes));
  std::memcpy(&s1, state[1], sizeof(Lanes));
  std::memcpy(&s2, state[2], sizeof(Lanes));
  std::memcpy(&s3, state[3], sizeof(Lanes));
  for (std::size_t k = 0; k < n; k += kLanes) {
    const Lanes s1x5 = (s1 << 2) + s1;
    const Lanes r = (s1x5 << 7) | (s1x5 >> 57);
    const Lanes result = (r << 3) + r;
    std::memcpy(out + k, &result, sizeof(Lanes));
    const Lanes t = s1 << 17;
    s2 ^= s0;
    s3 ^= s1;
    s1 ^= s2;
    s0 ^= s3;
    s2 ^= t;
    s3 = (s3 << 45) | (s3 >> 19);
  }
  std::memcpy(state[0], &s0, sizeof(Lanes));
  std::memcpy(state[1], &s1, sizeof(Lanes));
  std::memcpy(state[2], &s2, sizeof(Lanes));
  std::memcpy(state[3], &s3, sizeof(Lanes));
#else
  for (std::size_t k = 0; k < n; k += kLanes) {
    for (std::size_t j = 0; j < kLanes; ++j) {
      const std::uint64_t s1x5 = (state[1][j] << 2) + state[1][j];
      const std::uint64_t r = rotl(s1x5, 7);
      out[k + j] = (r << 3) + r;
      const std::uint64_t t = state[1][j] << 17;
      state[2][j] ^= state[0][j];
      state[3][j] ^= state[1][j];
      state[1][j] ^= state[2][j];
      state[0][j] ^= state[3][j];
      state[2][j] ^= t;
      state[3][j] = rotl(state[3][j], 45);
    }
  }
#endif
}

}  // namespace

void Rng::reseed(std::uint64_t seed) { state_ = splitmix_state(seed); }

void RngLanes::reseed(Rng& parent) {
  for (std::size_t j = 0; j < kLanes; ++j) {
    const auto lane = splitmix_state(parent.next_u64());
    for (std::size_t k = 0; k < 4; ++k) state_[k][j] = lane[k];
  }
}

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
// AVX-512 and AVX2 clones where the CPU has them, chosen at load time; SSE2 otherwise. They buy
// 6 % of the whole cycle: scripts/ab_tracker.sh without them, B/A 1.061 (means; 1.062 the median
// of the per-frame ratios) over 2000 cycles, 1.03-1.07 in shorter runs (AMD EPYC with AVX-512).
__attribute__((target_clones("avx512f", "avx2", "default")))
#endif
void RngLanes::fill(std::uint64_t* out, std::size_t n) {
  lanes_fill(state_, out, n);
}

// Acklam's rational approximation (relative error < 1.2e-9) refined by one Halley step.
double inverse_normal_cdf(double p) {
  static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02, -2.759285104469687e+02,
                                 1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                                 6.680131188771972e+01,  -1.328068155288572e+01};
  static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                                 -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                                 3.754408661907416e+00};
  constexpr double p_low = 0.02425;
  double x = 0.0;
  if (p < p_low) {
    const double q = std::sqrt(-2.0 * std::log(p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  } else if (p <= 1.0 - p_low) {
    const double q = p - 0.5;
    const double r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
  } else {
    const double q = std::sqrt(-2.0 * std::log(1.0 - p));
    x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  }
  const double e = 0.5 * std::erfc(-x / std::sqrt(2.0)) - p;
  const double u = e * std::sqrt(2.0 * M_PI) * std::exp(x * x / 2.0);
  return x - u / (1.0 + x * u / 2.0);
}

const NormalSlices& normal_slices() {
  static const NormalSlices slices = [] {
    // Slice i is the probability interval [i w, (i + 1) w) for w = 1 / 64, between the quantiles
    // q_i and q_i+1: conditional mean (phi(q_i) - phi(q_i+1)) / w and second moment
    // 1 + (q_i phi(q_i) - q_i+1 phi(q_i+1)) / w (phi and q phi vanish at -inf). The lower half's
    // slices; the upper half mirrors them (normal_from_bits).
    auto phi = [](double x) { return std::exp(-0.5 * x * x) / std::sqrt(2.0 * M_PI); };
    constexpr double w = 1.0 / (1 << kNormalSliceBits), points = 1 << kNormalPointBits;
    NormalSlices t{};
    for (int i = 0; i < kNormalEntries; ++i) {
      const bool first = i == 0;
      const double lo = first ? 0.0 : inverse_normal_cdf(i * w);
      const double hi = i + 1 == kNormalEntries ? 0.0 : inverse_normal_cdf((i + 1) * w);  // (the median)
      const double phi_lo = first ? 0.0 : phi(lo), phi_hi = phi(hi);
      const double mean = (phi_lo - phi_hi) / w;
      const double second = 1.0 + ((first ? 0.0 : lo * phi_lo) - hi * phi_hi) / w;
      // The uniform distribution with that mean and variance: width sqrt(12 variance), from
      // mean - width / 2, at the points' midpoints.
      const double width = std::sqrt(12.0 * std::max(0.0, second - mean * mean));
      t.step[i] = static_cast<float>(width / points);
      t.base[i] = static_cast<float>(mean - 0.5 * width + 0.5 * width / points);
    }
    return t;
  }();
  return slices;
}

}  // namespace pgt::grid
