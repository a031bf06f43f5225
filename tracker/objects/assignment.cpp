#include "tracker/objects/assignment.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pgt::objects {

std::vector<std::pair<int, int>> assign(const std::vector<std::vector<double>>& cost) {
  const int rows = static_cast<int>(cost.size());
  const int cols = rows ? static_cast<int>(cost[0].size()) : 0;
  if (rows == 0 || cols == 0) return {};
  // Square the problem; a forbidden or padded pair costs more than any set of allowed ones, so the
  // solver takes the most allowed pairs first, then the least cost.
  double finite_sum = 0;
  for (const auto& row : cost)
    for (const double c : row)
      if (std::isfinite(c)) finite_sum += std::abs(c);
  const double big = 2.0 * finite_sum + 1.0;
  const int n = std::max(rows, cols);
  auto a = [&](int r, int c) {  // 1-based
    if (r > rows || c > cols) return big;
    const double v = cost[static_cast<std::size_t>(r - 1)][static_cast<std::size_t>(c - 1)];
    return std::isfinite(v) ? v : big;
  };
  // e-maxx's formulation: u, v potentials; p[c] the row matched to column c; way[c] the path.
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(static_cast<std::size_t>(n + 1)), v(static_cast<std::size_t>(n + 1));
  std::vector<int> p(static_cast<std::size_t>(n + 1)), way(static_cast<std::size_t>(n + 1));
  for (int r = 1; r <= n; ++r) {
    p[0] = r;
    int c0 = 0;
    std::vector<double> minv(static_cast<std::size_t>(n + 1), inf);
    std::vector<char> used(static_cast<std::size_t>(n + 1), 0);
    do {
      used[static_cast<std::size_t>(c0)] = 1;
      const int r0 = p[static_cast<std::size_t>(c0)];
      double delta = inf;
      int c1 = 0;
      for (int c = 1; c <= n; ++c) {
        const auto uc = static_cast<std::size_t>(c);
        if (used[uc]) continue;
        const double cur = a(r0, c) - u[static_cast<std::size_t>(r0)] - v[uc];
        if (cur < minv[uc]) minv[uc] = cur, way[uc] = c0;
        if (minv[uc] < delta) delta = minv[uc], c1 = c;
      }
      for (int c = 0; c <= n; ++c) {
        const auto uc = static_cast<std::size_t>(c);
        if (used[uc]) u[static_cast<std::size_t>(p[uc])] += delta, v[uc] -= delta;
        else minv[uc] -= delta;
      }
      c0 = c1;
    } while (p[static_cast<std::size_t>(c0)] != 0);
    do {
      const int c1 = way[static_cast<std::size_t>(c0)];
      p[static_cast<std::size_t>(c0)] = p[static_cast<std::size_t>(c1)];
      c0 = c1;
    } while (c0);
  }
  std::vector<std::pair<int, int>> out;
  for (int c = 1; c <= cols; ++c) {
    const int r = p[static_cast<std::size_t>(c)];
    if (r >= 1 && r <= rows && std::isfinite(cost[static_cast<std::size_t>(r - 1)][static_cast<std::size_t>(c - 1)]))
      out.emplace_back(r - 1, c - 1);
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace pgt::objects
