#pragma once
// The search space of `pgt tune` (docs/tuning.md): which parameters vary and how, what is
// minimised, which constraints a trial must meet. Parsed from a YAML space file at the edge
// (read_space_file), checked against the parameter table and the scenarios (load_tuning_scenarios) before
// anything runs; every error is a ScenarioError "FILE:LINE: KEY: what".
//
// The search works on the unit cube: each parameter is one dimension x in [0, 1], mapped to a value
// by value_at (linear or log between min and max; rounded for integers; an index into the list for
// choices), so the optimiser never sees the parameters' units.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "evaluation/scenario/scenario.h"

namespace pgt::eval {

struct TuneParameter {
  enum class Kind { real, integer, choice };
  std::string key;                  // a `--set` key, e.g. tracker.particles_per_cell
  Kind kind = Kind::real;
  double min = 0, max = 1;          // real and integer
  bool log_scale = false;           // `scale: log`: x maps to exp(lerp(log min, log max, x))
  std::vector<std::string> values;  // choice, in the order given
  int line = 0;                     // of the key in the space file

  // The `--set` value at x in [0, 1] (clamped): reals with 6 significant digits, integers rounded
  // to the nearest in [min, max], choices values[floor(x * n)] (x = 1 is the last).
  std::string value_at(double x) const;
};

// A metric over a trial's runs: "SCENARIO/KEY" is the median over the seeds of KEY in that
// scenario's runs; a bare "KEY" is the mean over the scenarios of each one's median.
struct MetricRef {
  std::string text;      // as written
  std::string scenario;  // empty: every scenario
  std::string key;       // a metrics.json key, e.g. objects.leader.speed_mae_all_kmh
  int line = 0;
};

struct ObjectiveTerm {
  MetricRef metric;
  double weight = 1;     // any finite non-zero number; negative maximises the metric
};

struct TuneConstraint {
  MetricRef metric;
  std::optional<double> min, max;  // at least one
};

struct TuneSpace {
  std::filesystem::path file;
  std::string text;                               // the file's bytes: they go into the tuning's id
  std::vector<TuneParameter> parameters;          // in file order
  std::vector<ObjectiveTerm> objective;           // the weighted sum is minimised
  std::vector<TuneConstraint> constraints;
  std::optional<MetricRef> second_objective;      // given: two objectives, a Pareto front (NSGA-II)
  bool two_objectives() const { return second_objective.has_value(); }
};

// Reads and checks the file on its own: the keys it may hold, types, bounds (min < max, both > 0
// for a log scale, integers for integer parameters), non-empty value lists, weights, metric names'
// syntax and known metric keys. Throws ScenarioError "FILE:LINE: KEY: what".
TuneSpace read_space_file(const std::filesystem::path& file);
// The same from the file's text (a tuning folder keeps its space file's text in tune.json); `file`
// names it in messages.
TuneSpace parse_space(const std::string& text, const std::filesystem::path& file);

// Loads the scenarios a tuning runs and checks the space against each (the boundary of a tuning's
// inputs, so it throws rather than returning an error): every parameter key and every value the
// search can give it (the bounds, each choice) through the same apply_override + make_stage_configs
// path `pgt run` and `pgt sweep` take, on every scenario after the fixed `sets`; the table's type
// of each key (an int key must be `type: int`, a choice or bool key needs `values:`); and that each
// metric's scenario is one of the scenarios' names. Returns the scenarios' names in order. Throws
// ScenarioError naming the space file, the key and its line.
std::vector<std::string> load_tuning_scenarios(const TuneSpace& space, const std::vector<std::filesystem::path>& scenarios,
                                        const std::vector<Setting>& sets, std::optional<int> frames);

}  // namespace pgt::eval
