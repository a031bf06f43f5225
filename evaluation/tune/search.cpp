#include "evaluation/tune/search.h"

#include <cmath>
#include <memory>
#include <stdexcept>
#include <utility>

#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/algorithms/nsga2.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <pagmo/types.hpp>

namespace pgt::eval {
namespace {

// CMA-ES's initial step size on the unit cube: a third of each parameter's range.
constexpr double kSigma0 = 0.3;

// What the replayed search has been asked so far. Shared by every copy pagmo makes of the problem.
struct Replay {
  std::vector<const Evaluated*> known;          // the history, in the order pagmo asks for it
  std::size_t calls = 0;
  std::vector<pagmo::vector_double> asked;      // decision vectors past the history
  std::size_t objectives = 1;
};

// A pagmo user-defined problem on [0, 1]^dims whose fitness is the history's, then placeholders.
struct ReplayProblem {
  std::shared_ptr<Replay> replay;
  std::size_t dims = 1;

  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    Replay& r = *replay;
    const std::size_t n = r.calls++;
    if (n < r.known.size()) {
      if (r.known[n]->x != x)
        throw std::runtime_error("the trial history does not replay: trial " + std::to_string(n + 1) +
                                 " of the search has other parameters than pagmo asks for now (another seed, "
                                 "space or pagmo version made those trials)");
      return r.known[n]->f;
    }
    r.asked.push_back(x);
    return pagmo::vector_double(r.objectives, 0.0);  // never used: the algorithm is rebuilt next time
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {pagmo::vector_double(dims, 0.0), pagmo::vector_double(dims, 1.0)};
  }
  pagmo::vector_double::size_type get_nobj() const { return replay ? replay->objectives : 1; }
  std::string get_name() const { return "pgt tune trials"; }
};

}  // namespace

int default_population(int dims, int objectives) {
  const int lambda = std::max(5, 4 + static_cast<int>(std::floor(3.0 * std::log(std::max(1, dims)))));
  if (objectives == 1) return lambda;
  return std::max(8, (lambda + 3) / 4 * 4);
}

std::optional<params::ParameterError> validate(const SearchSettings& s) {
  if (s.dims < 1) return params::ParameterError{"dims", "the search needs at least one parameter"};
  if (s.objectives != 1 && s.objectives != 2) return params::ParameterError{"objectives", "one or two objectives"};
  if (s.objectives == 1 && s.population < 5)
    return params::ParameterError{"population", "CMA-ES needs at least 5 trials per generation"};
  if (s.objectives == 2 && (s.population < 8 || s.population % 4 != 0))
    return params::ParameterError{"population", "NSGA-II needs a multiple of 4 trials per generation, at least 8"};
  return std::nullopt;
}

NextBatch next_generation(const SearchSettings& s, const std::vector<std::vector<Evaluated>>& history) {
  if (auto error = validate(s)) throw std::invalid_argument(error->message);
  auto replay = std::make_shared<Replay>();
  replay->objectives = static_cast<std::size_t>(s.objectives);
  for (const auto& generation : history) {
    if (static_cast<int>(generation.size()) != s.population)
      throw std::invalid_argument("a generation of the history has " + std::to_string(generation.size()) +
                                  " trials, not " + std::to_string(s.population));
    for (const auto& e : generation) replay->known.push_back(&e);
  }
  const pagmo::problem problem{ReplayProblem{replay, static_cast<std::size_t>(s.dims)}};

  // Generation 1: pagmo's seeded random population. Then one evolve of (known generations) steps:
  // all but the last replay the history, the last asks for the batch.
  pagmo::population population{problem, static_cast<pagmo::population::size_type>(s.population), s.seed};
  NextBatch batch;
  batch.generation = static_cast<int>(history.size()) + 1;
  if (!history.empty()) {
    const auto steps = static_cast<unsigned>(history.size());
    pagmo::algorithm algorithm;
    if (s.objectives == 1) {
      // Defaults but sigma0 (the unit cube) and force_bounds (trials stay inside the space);
      // ftol and xtol 1e-6 end the search when a generation's objectives or steps are flat.
      algorithm = pagmo::algorithm{pagmo::cmaes(steps, -1, -1, -1, -1, kSigma0, 1e-6, 1e-6, false, true, s.seed)};
    } else {
      algorithm = pagmo::algorithm{pagmo::nsga2(steps, 0.95, 10., 0.01, 50., s.seed)};
    }
    population = algorithm.evolve(population);
  }
  if (replay->calls < replay->known.size())
    batch.stopped = true;  // CMA-ES stopped on its own before reaching the end of the history
  batch.x = std::move(replay->asked);
  if (batch.x.empty()) batch.stopped = true;
  if (!batch.x.empty() && static_cast<int>(batch.x.size()) != s.population)
    throw std::runtime_error("pagmo asked for " + std::to_string(batch.x.size()) + " trials in generation " +
                             std::to_string(batch.generation) + ", expected " + std::to_string(s.population));
  return batch;
}

}  // namespace pgt::eval
