#pragma once
// The tracker's random generator: xoshiro256** seeded through splitmix64, with a table-based
// standard normal. Every draw in the tracker goes through one of these, so a seed fixes a run.
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>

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
  // Four independent standard normal draws from one 64-bit word, 16 bits each (normal_from_bits).
  std::array<float, 4> normal4();
  float normal() { return normal4()[0]; }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::array<std::uint64_t, 4> state_{};
};

// Standard normal draws from 16 random bits, without table gathers: the top 6 bits pick one of
// 64 slices of N(0, 1) of equal probability, the low 10 bits one of 1024 evenly spaced points
// (midpoints) of a uniform distribution with that slice's conditional mean and variance. So the
// draws have mean 0 and variance 1 (exactly, before the tables' rounding to float), kurtosis
// 2.98 against the normal's 3, and tails cut at 3.07 sigma, which is what the diffusion of eq. 8
// needs. The upper 32 slices mirror the lower 32 (slice 63 - i, point 1023 - p, negated), so the
// draws are exactly symmetric and the tables hold 32 entries: four AVX2 registers each, where
// permutes and blends replace a gather. A draw is the same float operations on every code path.
constexpr int kNormalSliceBits = 6, kNormalPointBits = 10;
constexpr int kNormalEntries = 1 << (kNormalSliceBits - 1);  // the lower half's slices
struct NormalSlices {
  alignas(64) float base[kNormalEntries];  // slice i's first point
  alignas(64) float step[kNormalEntries];  // between its points
};
const NormalSlices& normal_slices();
// The draw of the low 16 bits of bits: the lower half's slice and point, mirrored for the upper
// half (bit 15) by flipping the 15 bits below it, and then negated.
inline float normal_from_bits(const NormalSlices& t, std::uint32_t bits) {
  const std::uint32_t upper = (bits >> 15) & 1u;
  const std::uint32_t field = (bits ^ (0x7FFFu * upper)) & 0x7FFFu;
  const std::uint32_t slice = field >> kNormalPointBits, point = field & ((1u << kNormalPointBits) - 1);
  const float v = t.base[slice] + t.step[slice] * static_cast<float>(static_cast<std::int32_t>(point));  // (exact)
  std::uint32_t v_bits;  // negated by its sign bit (no branch: upper is a coin toss)
  std::memcpy(&v_bits, &v, sizeof v_bits);
  v_bits ^= upper << 31;
  float out;
  std::memcpy(&out, &v_bits, sizeof out);
  return out;
}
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
  const NormalSlices& t = normal_slices();
  const std::uint64_t bits = next_u64();
  return {normal_from_bits(t, static_cast<std::uint32_t>(bits)), normal_from_bits(t, static_cast<std::uint32_t>(bits >> 16)),
          normal_from_bits(t, static_cast<std::uint32_t>(bits >> 32)), normal_from_bits(t, static_cast<std::uint32_t>(bits >> 48))};
}

}  // namespace pgt::grid
