#pragma once
// `pgt compare`: two bench outputs (suite or sweep folders) metric by metric across seeds.
//
// Reading (read_output) turns a folder into plain samples: per scenario, per flattened metric key,
// one value per run that has it (null and non-finite values are left out; a run's metrics.json
// through report/metrics_reader.h, the reader suite, sweep and tune use too). Comparing
// (compare_outputs, compare_metric) is pure: samples in, rows out.
//
// Statistics and verdict rules, per scenario and metric present in both outputs:
// - n, mean and sample std of each side; difference = new mean - base mean with its 95 % interval
//   from Welch's t (Welch-Satterthwaite df; welch.h). Significant: two-sided p < 0.05.
// - Both sides constant (std 0; e.g. one frame count on every seed): equal -> difference 0, interval
//   [0, 0], unchanged; different -> a certain change (p = 0, interval [d, d]), so improved or
//   regressed. A constant sample has no noise to hide a difference in.
// - Fewer than two values on either side (the one-seed suite): no t-test and no interval; the
//   verdict is "unchanged" when every value on both sides is the same number, else "changed",
//   which is never significant and never fails the comparison.
// - The verdict comes from the metric's declared direction (metric_directions.h): improved /
//   regressed when significant that way, else unchanged; "n/a" when the metric has no declared
//   direction or is declared "none" (difference reported, no verdict). A "target" metric
//   (grid.nees_mean, target 2) is judged by the same test on |x - target| per run, lower better;
//   its difference and interval are still of the raw values.
// - A metric is checked when a check of that scenario names it, in either output. The comparison
//   fails (exit 1) when a checked metric regressed; timing_ms.* count only when a check names them.
// - A broken NEW is a regression too (exit 1, each named in compare.md and compare.json "broken"):
//   a scenario of BASE that NEW lacks; a scenario whose runs failed in NEW (a larger share of its
//   runs than in BASE: an error, a crash, an unfinished sweep point); a checked metric that BASE
//   has a number of and NEW has none of, or lacks (missing, null, a string, non-finite) in a larger
//   share of its finished runs than BASE does. A scenario only NEW has is listed, not compared.
//   Two outputs with no scenario in common are bad input (exit 2): compare like with like.
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "evaluation/compare/metric_directions.h"

namespace pgt::eval {

// Bad input: a missing folder or file, unreadable JSON, outputs that do not match. One line,
// naming the file or the scenarios.
struct CompareInputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// One scenario of an output. For a sweep, one (scenario, swept parameter values) pair, its samples
// being the seeds' points.
struct ScenarioSamples {
  std::string key;                                            // name, or "name [k=v, k2=v2]" in a sweep
  std::string name;
  std::vector<std::pair<std::string, std::string>> params;    // swept parameters (sweeps only)
  std::vector<std::uint64_t> seeds;                           // the runs' seeds, where the output names them
  std::map<std::string, std::vector<double>> metrics;         // flattened key -> finite values, one per run
  std::set<std::string> checked;                              // metrics a check of this scenario names
  // The runs the output holds for this scenario (0: unknown), those that failed (error, crash,
  // unfinished), each failure in a few words ("seed 3: error: ..."), and per metric the runs that
  // had a value for it that is not a finite number (null, a string, NaN) or no value at all.
  int runs = 0, failed = 0;
  std::vector<std::string> failures;
};

struct OutputSamples {
  enum class Kind { suite, sweep } kind = Kind::suite;
  std::filesystem::path dir;
  std::vector<ScenarioSamples> scenarios;                     // sorted by key, keys unique
};

// A suite folder (summary.json: the multi-seed format, or the one-seed format whose per-scenario
// values are read from DIR/<name>/metrics.json) or a sweep folder (sweep.json, points/<i>/point.json
// and metrics.json; unfinished points are left out). Throws CompareInputError naming the file.
OutputSamples read_output(const std::filesystem::path& dir);


enum class Verdict { improved, regressed, unchanged, changed, not_applicable };
std::string to_string(Verdict verdict);  // "improved", "regressed", "unchanged", "changed", "n/a"

struct MetricComparison {
  std::string scenario, metric;
  std::optional<MetricDirection> direction;  // nullopt: not in the table
  bool checked = false;
  int n_base = 0, n_new = 0;
  double base_mean = 0, new_mean = 0;
  std::optional<double> base_std, new_std;   // sample std; absent for n < 2
  double difference = 0;                     // new_mean - base_mean
  // Welch's test of the raw values; absent when either n < 2.
  std::optional<double> ci_low, ci_high, t, df, p;
  // For Better::target: Welch's p of |x - target|; absent when either n < 2.
  std::optional<double> p_target;
  // The Mann-Whitney U test's two-sided p, of the raw values or, for Better::target, of |x - target|
  // (absent when either n < 2). The verdict rests on it when both sides have at least 4 values,
  // on Welch's p (of the raw values, or of |x - target|) below that.
  std::optional<double> p_rank;
  bool significant = false;
  Verdict verdict = Verdict::not_applicable;
};

// One metric's row (scenario, metric and checked left empty). Both samples non-empty.
MetricComparison compare_metric(const std::vector<double>& base, const std::vector<double>& now,
                                const std::optional<MetricDirection>& direction, double alpha = 0.05);

struct ScenarioComparison {
  std::string key;
  std::vector<std::string> only_base, only_new;  // metrics one side lacks (or has no finite value of)
};

// Why NEW is broken for one scenario or one of its checked metrics (metric empty: the scenario).
struct Breakage {
  std::string scenario, metric, what;
};

struct Comparison {
  std::filesystem::path base_dir, new_dir;
  std::vector<Breakage> broken;                // each a regression (exit 1)
  std::vector<std::string> only_new;           // scenarios only NEW has: listed, not compared
  OutputSamples::Kind kind = OutputSamples::Kind::suite;
  double alpha = 0.05;
  std::vector<ScenarioComparison> scenarios;
  std::vector<MetricComparison> rows;          // by scenario key, then metric key
};

// Every metric of every scenario both hold, and what is broken in NEW. Throws CompareInputError when
// the outputs are of different kinds or have no scenario in common (the message names the
// scenarios only one side has).
Comparison compare_outputs(const OutputSamples& base, const OutputSamples& now, double alpha = 0.05);

struct VerdictCounts {
  int rows = 0, improved = 0, regressed = 0, regressed_checked = 0, unchanged = 0, changed = 0, not_applicable = 0;
  int broken = 0;  // Comparison::broken
};
VerdictCounts count_verdicts(const Comparison& comparison);

// 1 when a checked metric regressed or NEW is broken, else 0.
int comparison_exit_code(const Comparison& comparison);

}  // namespace pgt::eval
