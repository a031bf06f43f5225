#include "tracker/grid/random.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace pgt::grid {
namespace {

TEST(Rng, InverseNormalCdfKnownValues) {
  EXPECT_NEAR(inverse_normal_cdf(0.5), 0.0, 1e-12);
  EXPECT_NEAR(inverse_normal_cdf(0.975), 1.959963984540054, 1e-9);
  EXPECT_NEAR(inverse_normal_cdf(0.001), -3.090232306167814, 1e-9);
}

TEST(Rng, NormalDrawsHaveUnitVarianceAndNoCorrelation) {
  Rng rng(1);
  const int n = 400000;
  double sum = 0, sum2 = 0, cross = 0, sum4 = 0;
  for (int i = 0; i < n / 4; ++i) {
    const auto d = rng.normal4();
    for (float v : d) {
      sum += v;
      sum2 += v * v;
      sum4 += static_cast<double>(v) * v * v * v;
    }
    cross += d[0] * d[1] + d[2] * d[3];
  }
  EXPECT_NEAR(sum / n, 0.0, 5.0 / std::sqrt(n));
  EXPECT_NEAR(sum2 / n, 1.0, 5.0 * std::sqrt(2.0 / n));
  EXPECT_NEAR(sum4 / n, 3.0, 0.1);  // kurtosis of a normal, less a little for the cut tails
  EXPECT_NEAR(cross / (n / 2), 0.0, 5.0 / std::sqrt(n / 2));
}

// Every one of the 65 536 values a 16-bit field can give, with equal weight: the distribution
// the diffusion draws from. Mean 0 and variance 1 (the slices carry the normal's conditional
// moments), symmetric, kurtosis near the normal's 3, tails cut near 3 sigma, and its CDF within
// 0.004 of the normal's everywhere.
TEST(Rng, NormalSlicesHaveTheNormalsMoments) {
  const NormalSlices& t = normal_slices();
  const int n = 1 << 16;
  std::vector<double> values(static_cast<std::size_t>(n));
  double sum = 0, sum2 = 0, sum4 = 0, asymmetry = 0;
  for (int k = 0; k < n; ++k) {
    const double v = normal_from_bits(t, static_cast<std::uint32_t>(k));
    values[static_cast<std::size_t>(k)] = v;
    sum += v;
    sum2 += v * v;
    sum4 += v * v * v * v;
  }
  for (int k = 0; k < n; ++k)
    asymmetry = std::max(asymmetry, std::abs(values[static_cast<std::size_t>(k)] + values[static_cast<std::size_t>(n - 1 - k)]));
  EXPECT_NEAR(sum / n, 0.0, 1e-6);
  EXPECT_NEAR(sum2 / n, 1.0, 1e-5);
  EXPECT_NEAR(sum4 / n, 2.98, 0.01);
  EXPECT_LT(asymmetry, 1e-5);
  std::sort(values.begin(), values.end());
  EXPECT_GT(values.back(), 3.0);
  EXPECT_LT(values.back(), 3.1);
  double ks = 0;
  for (int k = 0; k < n; ++k) {
    const double cdf = 0.5 * std::erfc(-values[static_cast<std::size_t>(k)] / std::sqrt(2.0));
    ks = std::max({ks, std::abs(cdf - static_cast<double>(k) / n), std::abs(cdf - static_cast<double>(k + 1) / n)});
  }
  EXPECT_LT(ks, 0.004);
}

TEST(Rng, UniformAndBelowStayInRange) {
  Rng rng(2);
  double sum = 0;
  for (int i = 0; i < 100000; ++i) {
    const float u = rng.uniform01();
    ASSERT_GE(u, 0.0f);
    ASSERT_LT(u, 1.0f);
    sum += u;
    ASSERT_LT(rng.below(7), 7u);
  }
  EXPECT_NEAR(sum / 100000, 0.5, 0.01);
}

TEST(Rng, SameSeedSameSequence) {
  Rng a(99), b(99), c(100);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const auto x = a.next_u64();
    ASSERT_EQ(x, b.next_u64());
    differs = differs || x != c.next_u64();
  }
  EXPECT_TRUE(differs);
}

// The SIMD lanes are eight ordinary xoshiro256** streams: lane j seeded with the parent's j-th
// word gives the same words as an Rng with that seed.
TEST(RngLanes, EachLaneIsTheScalarGenerator) {
  Rng parent(7), reference_parent(7);
  RngLanes lanes(parent);
  std::vector<Rng> reference;
  for (std::size_t j = 0; j < RngLanes::kLanes; ++j) reference.emplace_back(reference_parent.next_u64());
  EXPECT_EQ(parent.next_u64(), reference_parent.next_u64());  // reseed took one word per lane
  std::vector<std::uint64_t> words(RngLanes::padded(1000));
  for (int round = 0; round < 3; ++round) {  // the state carries over between fills
    lanes.fill(words.data(), 1000);
    for (std::size_t i = 0; i < words.size(); ++i)
      ASSERT_EQ(words[i], reference[i % RngLanes::kLanes].next_u64()) << "word " << i << " round " << round;
  }
}

}  // namespace
}  // namespace pgt::grid
