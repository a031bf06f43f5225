#pragma once
// The search steps of `pgt tune`, from pagmo2 (the only file that includes pagmo is search.cpp):
// CMA-ES for one objective, NSGA-II for two, on the unit cube [0, 1]^dims.
//
// Ask/tell by replay. pagmo's algorithms evolve a population and call the problem's fitness for
// each new individual; here the problem answers from the tuning's history (the fitness of the
// trials already run, in the order pagmo asked for them) and, past the history, records the
// decision vectors it is asked for and answers a placeholder. next_generation rebuilds the seeded
// population and algorithm, evolves exactly one generation past the known ones, and returns what
// that generation asked for: the next batch of trials. Nothing pagmo computes from a placeholder
// survives (the algorithm is rebuilt on every call), and a generation's samples never depend on
// that generation's own fitness (CMA-ES samples all lambda points first; NSGA-II breeds children
// from the previous population), so the batch is exactly what one uninterrupted evolve would have
// evaluated. Seeded: the same history and seed give the same batch, so a tuning resumes and merges
// from its trial folders alone.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "params/parameter_error.h"

namespace pgt::eval {

struct SearchSettings {
  int dims = 1;            // parameters
  int objectives = 1;      // 1: CMA-ES; 2: NSGA-II
  int population = 8;      // trials per generation (CMA-ES: >= 5; NSGA-II: >= 8, a multiple of 4)
  std::uint32_t seed = 1;  // pagmo's population and algorithm seed
};

// The population size used when none is given: CMA-ES's own default lambda = 4 + floor(3 ln dims)
// (at least 5, pagmo's minimum); NSGA-II: that rounded up to a multiple of 4, at least 8.
int default_population(int dims, int objectives);

// The first setting the search refuses, keyed "dims", "objectives" or "population" (CMA-ES needs
// at least 5 trials per generation, NSGA-II a multiple of 4, at least 8); nullopt when usable.
std::optional<params::ParameterError> validate(const SearchSettings& settings);

// One finished trial as the search saw it.
struct Evaluated {
  std::vector<double> x;  // decision vector in [0, 1]^dims
  std::vector<double> f;  // fitness, one value per objective (minimised; penalties for infeasible)
};

struct NextBatch {
  int generation = 1;                     // 1: the initial population
  std::vector<std::vector<double>> x;     // population decision vectors; empty: the search stopped
  bool stopped = false;                   // the algorithm ended on its own (CMA-ES's ftol/xtol)
};

// history[g] holds generation g + 1's trials, each exactly `population` in pagmo's order.
// Throws std::invalid_argument on bad settings, std::runtime_error when the history does not
// replay (a decision vector differs from what pagmo asks for: another seed, space or pagmo).
NextBatch next_generation(const SearchSettings& settings, const std::vector<std::vector<Evaluated>>& history);

}  // namespace pgt::eval
