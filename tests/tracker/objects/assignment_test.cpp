#include "tracker/objects/assignment.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace pgt::objects {
namespace {

constexpr double kNo = std::numeric_limits<double>::infinity();

TEST(Assignment, SquareOptimumNotGreedy) {
  // Greedy takes (0,0) = 1 and then must pay 10 + 10; the optimum is 2 + 2 + 3 = 7.
  const std::vector<std::vector<double>> cost = {{1, 2, 10}, {2, 10, 10}, {10, 10, 3}};
  const auto pairs = assign(cost);
  const std::vector<std::pair<int, int>> want = {{0, 1}, {1, 0}, {2, 2}};
  EXPECT_EQ(pairs, want);
}

TEST(Assignment, RectangularBothWays) {
  const std::vector<std::vector<double>> wide = {{5, 1, 9, 4}, {2, 8, 9, 1}};
  const std::vector<std::pair<int, int>> want_wide = {{0, 1}, {1, 3}};
  EXPECT_EQ(assign(wide), want_wide);
  const std::vector<std::vector<double>> tall = {{5, 2}, {1, 8}, {9, 9}, {4, 1}};
  const std::vector<std::pair<int, int>> want_tall = {{1, 0}, {3, 1}};
  EXPECT_EQ(assign(tall), want_tall);
}

TEST(Assignment, ForbiddenPairsAreNeverTakenAndMostPairsWin) {
  // Row 0 can only take column 0; taking (1, 0) = 0.1 would leave row 0 unpaired.
  const std::vector<std::vector<double>> cost = {{5, kNo}, {0.1, 7}};
  const std::vector<std::pair<int, int>> want = {{0, 0}, {1, 1}};
  EXPECT_EQ(assign(cost), want);
  const std::vector<std::vector<double>> none = {{kNo, kNo}, {kNo, kNo}};
  EXPECT_TRUE(assign(none).empty());
  EXPECT_TRUE(assign({}).empty());
}

TEST(Assignment, MatchesBruteForceOnSeededRandomMatrices) {
  std::uint64_t s = 12345;
  auto next = [&] {
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(s >> 11) / 9007199254740992.0;
  };
  for (int trial = 0; trial < 50; ++trial) {
    const int n = 5;
    std::vector<std::vector<double>> cost(n, std::vector<double>(n));
    for (auto& row : cost)
      for (double& c : row) c = next() < 0.2 ? kNo : std::floor(next() * 100);
    // Brute force: most pairs, then least cost, over all permutations.
    std::vector<int> perm = {0, 1, 2, 3, 4};
    int best_pairs = -1;
    double best_cost = 0;
    do {
      int pairs = 0;
      double total = 0;
      for (int r = 0; r < n; ++r)
        if (std::isfinite(cost[r][perm[r]])) ++pairs, total += cost[r][perm[r]];
      if (pairs > best_pairs || (pairs == best_pairs && total < best_cost)) best_pairs = pairs, best_cost = total;
    } while (std::next_permutation(perm.begin(), perm.end()));
    const auto got = assign(cost);
    double total = 0;
    for (const auto& [r, c] : got) total += cost[r][c];
    EXPECT_EQ(static_cast<int>(got.size()), best_pairs) << "trial " << trial;
    EXPECT_DOUBLE_EQ(total, best_cost) << "trial " << trial;
  }
}

}  // namespace
}  // namespace pgt::objects
