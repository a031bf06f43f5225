// The ask/tell replay of search.h against pagmo's own uninterrupted evolve on analytic problems: the
// batches it hands out, generation by generation, must be exactly the individuals one evolve call
// evaluates, in the same order; and the search must find a known optimum.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/algorithms/nsga2.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>

#include "evaluation/tune/search.h"

namespace pgt::eval {
namespace {

using Vector = std::vector<double>;

// A shifted sphere (optimum at 0.3, 0.7, 0.55, ...) and a two-objective problem (ZDT1-like on the
// cube), as closed forms.
Vector sphere(const Vector& x) {
  double f = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double d = x[i] - (i % 2 ? 0.7 : (i == 0 ? 0.3 : 0.55));
    f += d * d;
  }
  return {f};
}
Vector two_objectives(const Vector& x) {
  double g = 0;
  for (std::size_t i = 1; i < x.size(); ++i) g += x[i];
  g = 1 + 9 * g / std::max<std::size_t>(1, x.size() - 1);
  return {x[0], g * (1 - std::sqrt(x[0] / g))};
}

// pagmo's own run: the same bounds, seed and settings as search.cpp, every fitness call recorded.
struct Recording {
  std::shared_ptr<std::vector<Vector>> calls = std::make_shared<std::vector<Vector>>();
  std::size_t dims = 2, objectives = 1;
  Vector fitness(const Vector& x) const {
    calls->push_back(x);
    return objectives == 1 ? sphere(x) : two_objectives(x);
  }
  std::pair<Vector, Vector> get_bounds() const { return {Vector(dims, 0.0), Vector(dims, 1.0)}; }
  pagmo::vector_double::size_type get_nobj() const { return objectives; }
};

std::vector<Vector> uninterrupted(const SearchSettings& s, unsigned generations) {
  Recording rec;
  rec.dims = static_cast<std::size_t>(s.dims);
  rec.objectives = static_cast<std::size_t>(s.objectives);
  pagmo::population pop{pagmo::problem{rec}, static_cast<pagmo::population::size_type>(s.population), s.seed};
  pagmo::algorithm algo = s.objectives == 1
                              ? pagmo::algorithm{pagmo::cmaes(generations, -1, -1, -1, -1, 0.3, 1e-6, 1e-6, false, true, s.seed)}
                              : pagmo::algorithm{pagmo::nsga2(generations, 0.95, 10., 0.01, 50., s.seed)};
  algo.evolve(pop);
  return *rec.calls;
}

// The replay: generation by generation, each batch evaluated and told back as history.
std::vector<std::vector<Evaluated>> replayed(const SearchSettings& s, int generations) {
  std::vector<std::vector<Evaluated>> history;
  for (int g = 0; g < generations; ++g) {
    const NextBatch batch = next_generation(s, history);
    EXPECT_EQ(batch.generation, g + 1);
    if (batch.stopped) break;
    std::vector<Evaluated> evaluated;
    for (const auto& x : batch.x) evaluated.push_back({x, s.objectives == 1 ? sphere(x) : two_objectives(x)});
    history.push_back(std::move(evaluated));
  }
  return history;
}

TEST(TuneSearch, CmaesReplayEqualsOneUninterruptedEvolve) {
  SearchSettings s;
  s.dims = 3;
  s.objectives = 1;
  s.population = default_population(3, 1);
  s.seed = 7;
  EXPECT_EQ(s.population, 7);  // 4 + floor(3 ln 3)
  const auto history = replayed(s, 6);
  ASSERT_EQ(history.size(), 6u);
  const auto calls = uninterrupted(s, 5);  // the initial population, then 5 generations
  std::size_t k = 0;
  for (const auto& generation : history)
    for (const auto& e : generation) {
      ASSERT_LT(k, calls.size());
      EXPECT_EQ(e.x, calls[k]) << "trial " << k;
      ++k;
    }
  EXPECT_EQ(k, calls.size());
}

TEST(TuneSearch, Nsga2ReplayEqualsOneUninterruptedEvolve) {
  SearchSettings s;
  s.dims = 3;
  s.objectives = 2;
  s.population = default_population(3, 2);
  s.seed = 11;
  EXPECT_EQ(s.population, 8);
  const auto history = replayed(s, 4);
  ASSERT_EQ(history.size(), 4u);
  const auto calls = uninterrupted(s, 3);
  std::size_t k = 0;
  for (const auto& generation : history)
    for (const auto& e : generation) {
      ASSERT_LT(k, calls.size());
      EXPECT_EQ(e.x, calls[k]) << "trial " << k;
      ++k;
    }
  EXPECT_EQ(k, calls.size());
}

TEST(TuneSearch, SeededBatches) {
  SearchSettings s;
  s.dims = 2;
  s.population = 6;
  s.seed = 3;
  const auto a = replayed(s, 3), b = replayed(s, 3);
  ASSERT_EQ(a.size(), 3u);
  for (std::size_t g = 0; g < a.size(); ++g)
    for (std::size_t i = 0; i < a[g].size(); ++i) EXPECT_EQ(a[g][i].x, b[g][i].x);
  s.seed = 4;
  const auto c = replayed(s, 1);
  EXPECT_NE(a[0][0].x, c[0][0].x);
}

TEST(TuneSearch, CmaesFindsTheSpheresOptimum) {
  SearchSettings s;
  s.dims = 2;
  s.population = 8;
  s.seed = 1;
  const auto history = replayed(s, 25);
  double best = 1e9;
  Vector best_x;
  for (const auto& g : history)
    for (const auto& e : g)
      if (e.f[0] < best) best = e.f[0], best_x = e.x;
  EXPECT_LT(best, 1e-4);
  EXPECT_NEAR(best_x[0], 0.3, 0.01);
  EXPECT_NEAR(best_x[1], 0.7, 0.01);
}

TEST(TuneSearch, AHistoryThatDoesNotReplayIsRefused) {
  SearchSettings s;
  s.dims = 2;
  s.population = 5;
  auto history = replayed(s, 2);
  ASSERT_EQ(history.size(), 2u);
  history[0][2].x[1] += 1e-9;  // not the individual pagmo asks for
  EXPECT_THROW(next_generation(s, history), std::runtime_error);
  history.resize(1);
  history[0].pop_back();  // a generation short of trials
  EXPECT_THROW(next_generation(s, history), std::invalid_argument);
  s.population = 4;
  EXPECT_THROW(next_generation(s, {}), std::invalid_argument);  // CMA-ES needs 5
  auto population = [](int n, int objectives) { return validate(SearchSettings{3, objectives, n, 1}); };
  EXPECT_FALSE(population(12, 2).has_value());
  ASSERT_TRUE(population(10, 2).has_value());
  EXPECT_EQ(population(10, 2)->key, "population");
  EXPECT_EQ(population(4, 1)->text(), "population: CMA-ES needs at least 5 trials per generation");
  EXPECT_EQ(validate(SearchSettings{0, 1, 8, 1})->key, "dims");
}

}  // namespace
}  // namespace pgt::eval
