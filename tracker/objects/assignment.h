#pragma once
// Global assignment (Kuhn-Munkres / Hungarian, O(n^3) with potentials): the pairing of rows and
// columns of least total cost. Pairs whose cost is not finite are forbidden (outside a gate).
// Used to associate tracks with measurements, and by the evaluation to match truth with tracks.
#include <utility>
#include <vector>

namespace pgt::objects {

// cost[r][c]; every row has the same length. Returns the (row, column) pairs, ascending by row:
// each row and column at most once, no forbidden pair, of least total cost among the assignments
// with the most pairs.
std::vector<std::pair<int, int>> assign(const std::vector<std::vector<double>>& cost);

}  // namespace pgt::objects
