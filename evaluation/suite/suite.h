#pragma once
// `pgt suite`: every scenario of a folder at each seed, each run a `pgt run` child process (libsumo
// holds one simulation per process, so -j N is N children), then the checks judged over the seeds.
//
// A check's values are its metric in each seed's run; `over` picks the statistic held against the
// bounds: median (default), mean, worst (the value farthest past, or nearest to, a bound) or every
// (each seed on its own). A check with `expect_fail` that fails is an expected failure (xfail) and
// does not fail the suite; one that passes is an unexpected pass (xpass), reported so its bound can
// be tightened, and does not fail the suite either.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "evaluation/stats/summary.h"
#include "evaluation/scenario/scenario.h"

namespace pgt::eval {

struct SuiteSpec {
  std::vector<std::filesystem::path> scenarios;             // scenario folders
  std::vector<std::uint64_t> seeds;                          // empty: one run at each scenario's own seed
  std::optional<int> frames;                                 // --frames for every run
  std::vector<Setting> sets;                                 // --params and --set for every run, in order
  std::vector<std::string> run_flags;                        // further flags for every `pgt run` (e.g. --no-cache)
  std::filesystem::path out;                                 // OUT/<name>/ (one seed) or OUT/<name>/seed_<s>/
  int jobs = 1;
  bool report = true;                                        // each run's plots, panels and report.html
  std::filesystem::path exe = "/proc/self/exe";              // the pgt binary for the runs
};

// One `pgt run` of the suite.
struct SuiteRun {
  std::optional<std::uint64_t> seed;   // as asked; nullopt: the scenario's own (then `run_seed`)
  std::uint64_t run_seed = 0;          // the seed the run reports in metrics.json
  std::filesystem::path dir;           // relative to the suite's out
  int exit_code = 0;                   // 0, 1 (a check failed), 2 (bad input or fault), 128 + signal
  double seconds = 0;
  std::string error;                   // when the run did not finish: the last line of its run.log
  std::map<std::string, double> metrics;  // metrics.json flattened to dotted keys (numbers only)
  std::vector<std::optional<double>> check_values;  // the run's value of each check, in check order
  bool finished() const { return exit_code == 0 || exit_code == 1; }
};

// One check over the seeds.
struct SuiteCheck {
  CheckSpec spec;
  std::vector<std::optional<double>> values;  // per run, in run order; nullopt: not computed
  std::vector<bool> passes;                   // each value against the bounds
  std::optional<double> value;                // the statistic `spec.over` selects
  bool pass = false;
  std::string status() const { return pass ? (spec.expect_fail ? "xpass" : "pass") : (spec.expect_fail ? "xfail" : "fail"); }
  bool unexpected_failure() const { return !pass && !spec.expect_fail; }
};

struct SuiteScenario {
  std::string name;
  std::vector<SuiteRun> runs;
  std::map<std::string, SampleSummary> metrics;               // over the finished runs
  std::map<std::string, std::vector<std::optional<double>>> values;  // per run, in run order
  std::vector<SuiteCheck> checks;
  std::string error;                                          // the scenario could not be loaded
  bool errored() const;                                       // a run or the scenario failed to run
  std::string status() const;                                 // pass | fail | error
};

struct SuiteResult {
  std::vector<std::uint64_t> seeds;     // as asked (empty: each scenario's own)
  std::vector<SuiteScenario> scenarios;
  bool errors() const;                  // a run could not finish: exit 2
  bool pass() const;                    // no error and no unexpected failure: exit 0, else 1
};

// Judges one check on its per-run values (pure; the suite's rule, tested on its own).
SuiteCheck judge_check(const CheckSpec& spec, const std::vector<std::optional<double>>& values);

// Runs the suite; `progress` gets one line per run started and finished. Throws ScenarioError
// when a scenario cannot be loaded (before anything runs), std::runtime_error when a run cannot start.
SuiteResult run_suite(const SuiteSpec& spec, const std::function<void(const std::string&)>& progress = {});

// summary.json, junit.xml, the table printed at the end, and the suite's report.html.
std::string summary_json_text(const SuiteResult& result);
std::string junit_xml_text(const SuiteResult& result);
std::string suite_table(const SuiteResult& result);
std::string suite_report_html(const SuiteResult& result, const std::filesystem::path& out);
// A Markdown page of the checks and each scenario's headline metrics (median and range over the
// seeds): docs/results.md is this page, so no figure is copied by hand.
// `command`: the command line that made it, quoted on the page so it can be made again.
std::string suite_markdown(const SuiteResult& result, const std::string& command);

}  // namespace pgt::eval
