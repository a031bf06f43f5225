#pragma once
// The tracker's random generator: xoshiro256** seeded through splitmix64, with a table-based
// standard normal. Every draw in the tracker goes through one of these, so a seed fixes a run.
#include <array>
#include <cstddef>
#include <cstdint>

namespace pgt::grid {

class Rng {
 public:
  explicit Rng(std::uint64_t seed = 1) { reseed(seed); }
  void reseed(std::uint64_t seed);

  std::uint64_t next_u64() {
    const std::uint64_t result = rotl(state_[1] * 5, 7) * 9;
    const std::uint64_t t = state_[1] << 17;
    state_[2] ^= state_[0];
    state_[3] ^= state_[1];
    state_[1] ^= state_[2];
    state_[0] ^= state_[3];
    state_[2] ^= t;
    state_[3] = rotl(state_[3], 45);
    return result;
  }
  // Uniform in [0, 1) with 24 bits of resolution (exactly representable floats).
  float uniform01() { return static_cast<float>(next_u64() >> 40) * 0x1.0p-24f; }
  float uniform(float lo, float hi) { return lo + (hi - lo) * uniform01(); }
  // Uniform integer in [0, n), n > 0 (Lemire's multiply-shift; bias below 2^-32 for n < 2^32).
  std::uint32_t below(std::uint32_t n) {
    return static_cast<std::uint32_t>(((next_u64() >> 32) * static_cast<std::uint64_t>(n)) >> 32);
  }
  // Four independent standard normal draws from one 64-bit word (see normal_from_bits).
  std::array<float, 4> normal4();
  float normal() { return normal4()[0]; }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::array<std::uint64_t, 4> state_{};
};

// Standard normal quantile table: entry i is the inverse normal CDF at (i + 0.5) / 4096, scaled
// so that the table has variance exactly 1. A 12-bit index into it is an exact draw from a
// 4096-point discretisation of N(0, 1) (symmetric, tails cut at 3.5 sigma), which is what the
// diffusion of eq. 8 needs: the 16 KB table stays in the L1 cache, so four draws cost one
// 64-bit random word and four loads instead of a Box-Muller or ziggurat draw each.
constexpr int kNormalTableBits = 12;
const float* normal_quantile_table();
double inverse_normal_cdf(double p);

// Eight independent xoshiro256** streams advanced in step, for the per-particle draws of the
// hot loops. The lanes do not depend on each other, so fill() runs them in SIMD registers where
// the CPU has them; integer arithmetic makes every code path give the same words bit for bit.
class RngLanes {
 public:
  static constexpr std::size_t kLanes = 8;
  RngLanes() = default;
  explicit RngLanes(Rng& parent) { reseed(parent); }
  void reseed(Rng& parent);  // each lane from its own splitmix64 seed drawn from parent
  // Writes n words (n rounded up to a multiple of kLanes: out must hold that many): word
  // kLanes * k + j is the k-th output of lane j.
  void fill(std::uint64_t* out, std::size_t n);
  static std::size_t padded(std::size_t n) { return (n + kLanes - 1) / kLanes * kLanes; }

 private:
  alignas(64) std::uint64_t state_[4][kLanes] = {};
};

inline std::array<float, 4> Rng::normal4() {
  const float* table = normal_quantile_table();
  const std::uint64_t bits = next_u64();
  constexpr std::uint64_t mask = (1u << kNormalTableBits) - 1;
  return {table[bits & mask], table[(bits >> 16) & mask], table[(bits >> 32) & mask], table[(bits >> 48) & mask]};
}

}  // namespace pgt::grid
