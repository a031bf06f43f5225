#pragma once
// `pgt tune` (docs/tuning.md): a seeded search over the tracker's parameters, each trial the given
// scenarios x seeds as `pgt run` child processes through the sweep machinery (one sweep folder per
// trial), each objective term the median over the seeds of a metric.
//
// A tuning folder DIR holds tune.json (what defines the tuning; its id names it), trials/<n>/ (a
// sweep folder per trial and trial.json, written last once the trial is judged), and the outputs
// trials.csv, best.yaml, pareto.csv (two objectives) and report.html. Trial 0 is the baseline: the
// scenarios' defaults. Trials 1, 2, ... are the search's, generation by generation in pagmo's order
// (search.h); a generation's trials run as one batch (locally, or as a Slurm job array).
//
// The search state is the history of finished trials: scan_tuning replays it and names the next
// batch, so rerunning the command resumes, and --merge after an array plans the next generation.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "evaluation/scenario/scenario.h"
#include "evaluation/sweep/sweep.h"
#include "evaluation/tune/search.h"
#include "evaluation/tune/space.h"

namespace pgt::eval {

// What defines a tuning; its id hashes everything but `budget` and `out` (so a larger --budget
// continues a tuning).
struct TuneSpec {
  std::vector<std::filesystem::path> scenarios;  // scenario folders
  TuneSpace space;
  std::vector<std::uint64_t> seeds;              // empty: each scenario's own sumo.seed
  std::optional<int> frames;                     // --frames for every run
  std::vector<Setting> sets;                     // fixed --params and --set, before the trial's values
  int budget = 40;                               // search trials (the baseline aside), whole generations
  std::optional<int> population;                 // trials per generation; nullopt: default_population
  std::uint32_t seed = 1;                        // the search's seed (pagmo)
  std::filesystem::path out;                     // the tuning folder
};

// The most runs a tuning may ask for, trials x scenarios x seeds (as a sweep's million points).
inline constexpr long long kMaxTuneRuns = 1'000'000;

struct Tuning {
  std::string id;                          // 16 hex digits
  TuneSpec spec;                           // paths absolute
  std::vector<std::string> scenario_names; // in the order given
  // scenario_input_digest of each scenario, in order: a trial finished on other contents or by
  // another build of the bench is not finished.
  std::vector<std::string> contents;
  SearchSettings search;
  int generations() const { return spec.budget / search.population; }
};

// Checks everything before anything runs (the scenarios load, every parameter key and value through
// the parameter table on every scenario, the metrics' scenarios, the budget against the population)
// and computes the id. Throws ScenarioError with one line.
Tuning make_tuning(TuneSpec spec);

// Creates DIR and writes tune.json, or checks that the one there is this tuning's (its budget is
// updated to this one's). Throws ScenarioError when DIR holds another tuning or a sweep.
void claim_tune_folder(const Tuning& tuning);

// A tuning folder's tuning as its tune.json defines it (the space from its stored text). budget:
// when given, replaces the stored one. Throws ScenarioError naming the file.
Tuning read_tuning(const std::filesystem::path& dir);

struct Trial {
  int number = 0;                                         // 0: the baseline
  int generation = 0;                                     // 0: the baseline; 1: the initial population
  int index = 0;                                          // within its generation
  std::vector<double> x;                                  // decision vector in [0, 1]^dims (empty: baseline)
  std::vector<std::pair<std::string, std::string>> params;  // the `--set` values (empty: the defaults)
};

struct TrialResult {
  Trial trial;
  std::vector<double> terms;                // per objective term: its metric's value (NaN: missing)
  std::vector<double> constraints;          // per constraint: its metric's value (NaN: missing)
  double second = std::numeric_limits<double>::quiet_NaN();  // the second objective (two objectives)
  double total = std::numeric_limits<double>::quiet_NaN();   // sum of weight x term
  bool feasible = false;
  std::string reason;                       // why not feasible
  std::vector<double> fitness;              // what the search minimised (penalised when infeasible)
  double seconds = 0;                       // wall time of the trial's runs
  // Per scenario, the median over the seeds of every numeric metric of its runs.
  std::map<std::string, std::map<std::string, double>> medians;
};

// The trial number of a search trial: 1 + (generation - 1) x population + index.
int trial_number(const Tuning& tuning, int generation, int index);
std::filesystem::path trial_dir(const Tuning& tuning, int number);

// The finished trial's result when DIR/trials/<n>/trial.json belongs to this tuning and to this
// trial (its number, decision vector and values); nullopt otherwise.
std::optional<TrialResult> finished_trial(const Tuning& tuning, const Trial& trial);

struct TuneState {
  std::vector<TrialResult> finished;       // the baseline (when finished), then search trials in order
  std::vector<Trial> pending;              // the next batch: the baseline if not finished, and the
                                           // unfinished trials of the first unfinished generation
  int generation = 0;                      // of the pending search trials (0: none pending)
  int generations_done = 0;                // whole generations finished
  bool stopped = false;                    // the algorithm ended before the budget
  bool complete() const { return pending.empty(); }
};

// Replays the history in the folder. Throws std::runtime_error when it does not replay.
TuneState scan_tuning(const Tuning& tuning);

// The trial's objective, constraints and fitness from its runs' metrics (pure): per scenario, one
// flattened metrics map per seed; run_errors: one line per run that failed (the trial infeasible).
TrialResult judge_trial(const Tuning& tuning, const Trial& trial,
                        const std::map<std::string, std::vector<std::map<std::string, double>>>& runs,
                        const std::vector<std::string>& run_errors);

struct TrialRunOptions {
  std::filesystem::path exe = "/proc/self/exe";  // the pgt binary for the runs
  int jobs = 1;                                  // runs at a time within the trial
  std::vector<std::string> run_args;             // appended to every `pgt run` (--cache DIR, --no-cache)
  std::function<void(const PointEvent&)> on_event;
};

// Runs the trial's runs that are not finished (a sweep in trial_dir), judges it and writes
// trial.json last. A run that exits 2 makes the trial infeasible (the values broke it); one ended by
// a signal leaves the trial unfinished (nullopt), to run again. Throws std::runtime_error when a run
// cannot start.
std::optional<TrialResult> run_trial(const Tuning& tuning, const Trial& trial, const TrialRunOptions& options);

// A generation's trials for a Slurm array: JSON with the tuning's id and folder and one entry per
// trial; read_tune_plan checks it against the folder's tune.json.
std::string tune_plan_json(const Tuning& tuning, const TuneState& state);
struct TunePlan {
  Tuning tuning;
  std::vector<Trial> trials;
};
TunePlan read_tune_plan(const std::filesystem::path& file);

struct TuneOutputs {
  std::filesystem::path csv, best, pareto, report;  // pareto empty: one objective; best empty: no feasible trial
  std::optional<TrialResult> best_trial;
};

// trials.csv, best.yaml, pareto.csv (two objectives) and report.html from the finished trials.
// Throws std::runtime_error when gnuplot fails.
TuneOutputs write_tune_outputs(const Tuning& tuning, const TuneState& state);

// The non-dominated feasible trials on (total, second), by total (pure).
std::vector<const TrialResult*> pareto_front(const std::vector<TrialResult>& results);
// The feasible search trial with the lowest total (two objectives: the front's lowest total);
// nullptr when none is feasible.
const TrialResult* best_trial(const std::vector<TrialResult>& results);

// best.yaml's text: a comment line, then `key: value` per parameter (usable with --params).
std::string best_yaml(const Tuning& tuning, const TrialResult& best, const TrialResult* baseline);

}  // namespace pgt::eval
