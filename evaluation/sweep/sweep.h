#pragma once
// Parameter sweeps (`pgt sweep`): the Cartesian product of scenarios x parameter values x seeds,
// each point a full `pgt run` in its own folder, run as child processes of the pgt binary (so
// libsumo's one simulation per process holds and -j N is N children), then merged into
// sweep.csv and report.html. The same plan runs locally, or point by point as a Slurm job array.
//
// A sweep folder DIR holds sweep.json (the plan, whose id names the sweep), points/<i>/ (one
// `pgt run --no-report` each, its run.log, and point.json written last once the run finished)
// and, after a merge, sweep.csv, sweep.md, report.html and plots/ (written by sweep_report.h).
// This room may use the pipeline (to check a plan's settings), the metrics reader and io.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "evaluation/scenario/scenario.h"

namespace pgt::eval {

struct SweepParameter {
  std::string key;                  // a `--set` key, e.g. tracker.particles_per_cell
  std::vector<std::string> values;  // in the order given
};

// What defines a sweep; its id is a hash of everything here but `out`.
struct SweepSpec {
  std::vector<std::filesystem::path> scenarios;                // scenario folders, absolute
  std::vector<SweepParameter> parameters;
  std::vector<std::uint64_t> seeds;                            // empty: each scenario's sumo.seed
  std::optional<int> frames;                                   // --frames for every point
  std::vector<Setting> sets;                                   // fixed --params and --set, before the parameters
  std::filesystem::path out;                                   // the sweep folder, absolute
};

struct SweepPoint {
  int index = 0;
  std::filesystem::path scenario;
  std::string scenario_name;                                   // the scenario's `name`
  std::vector<std::pair<std::string, std::string>> params;     // one value per swept parameter, in order
  std::optional<std::uint64_t> seed;
};

struct SweepPlan {
  std::string id;                   // 16 hex digits
  SweepSpec spec;
  // Scenario folder -> scenario_input_digest (pipeline/input_digest.h) as the plan was made: a point
  // finished on other contents (an edited scenario.yaml, route file or include) or by another build
  // of the bench is not finished.
  std::map<std::string, std::string> contents;
  std::vector<SweepPoint> points;   // scenarios outermost, then parameters in order, seeds innermost
};

// "KEY=V1,V2,..." -> {KEY, {V1, V2, ...}}. Throws ScenarioError on a missing key, an empty list,
// an empty or repeated value.
SweepParameter parse_sweep_parameter(const std::string& text);

// "3", "1-5" or "1,4,7" (and mixtures such as "1-3,9"). Throws ScenarioError on bad text,
// A > B or a repeated seed.
std::vector<std::uint64_t> parse_seeds(const std::string& text);

// Builds the plan: checks that every scenario loads and that every parameter value passes the
// same apply_override + make_stage_configs path `pgt run` uses, on every scenario; computes the
// id and numbers the points. Throws ScenarioError (one line, naming the key) before anything runs.
SweepPlan make_plan(SweepSpec spec);

// The plan as JSON: the spec, the id and one line per point.
std::string plan_json(const SweepPlan& plan);

// Reads a plan file written by plan_json. The spec is re-planned and its id compared with the
// stored one, so an edited or truncated plan is refused. out: the sweep folder to use instead of
// the plan's (empty: the plan's). Throws ScenarioError naming the file.
SweepPlan read_plan(const std::filesystem::path& file, const std::filesystem::path& out = {});

// Creates the sweep folder and writes sweep.json there, or checks that the one there is this
// sweep's. Throws ScenarioError when the folder holds another sweep.
void claim_sweep_folder(const SweepPlan& plan);

std::filesystem::path point_dir(const SweepPlan& plan, int index);

// A point is finished when its point.json names this sweep's id, its index, scenario, parameters,
// seed, frames and fixed sets, and records exit code 0 or 1, and metrics.json reads whole. A folder
// without point.json (a run that died, or is still running) is never finished.
bool point_finished(const SweepPlan& plan, const SweepPoint& point);
// The finished point's `pgt run` exit code (0, or 1 when a check failed); nullopt when not finished.
std::optional<int> point_exit_code(const SweepPlan& plan, const SweepPoint& point);

struct PointEvent {
  enum class Kind { skipped, started, finished, failed } kind = Kind::started;
  const SweepPoint* point = nullptr;
  int exit_code = 0;                // the child's exit status; 128 + signal when it was killed
  double seconds = 0;
  int done = 0, failed = 0, running = 0, total = 0;  // counts after this event
};

struct SweepRunOptions {
  std::filesystem::path exe = "/proc/self/exe";  // the pgt binary that runs `pgt run`
  int jobs = 1;                                  // children at a time
  std::vector<std::string> run_args;             // appended to every point's `pgt run` (--cache DIR, --no-cache)
  std::function<void(const PointEvent&)> on_event;
};

struct SweepRunSummary {
  int ran = 0, skipped = 0, failed = 0;
  std::vector<int> failed_points;
};

// Runs the points of `indices` (all when empty) that are not finished, `jobs` at a time. Each
// child is `exe run SCENARIO --no-report --out DIR/points/<i> [--frames N] [--seed S]
// [--set K=V]...` with its output in run.log. Exit 0 or 1 (a check failed) finishes the point and
// point.json is written (tmp + rename); 2 or a signal is a failure, recorded in failed.json and
// rerun next time. Throws std::runtime_error when a child cannot be started.
SweepRunSummary run_sweep(const SweepPlan& plan, const SweepRunOptions& options, const std::vector<int>& indices = {});

struct MergeSummary {
  int points = 0, finished = 0;
  bool checks_pass = true;                      // every check of every finished point passed
  std::vector<int> unfinished;                  // failed, missing or still running
  std::filesystem::path csv, report;
  std::filesystem::path markdown;               // sweep.md (a column per value of the first parameter); empty: none swept
};

// The finished points of the sweep in `dir` into DIR/sweep.csv (one row per finished point:
// point, scenario, each parameter, seed, checks_passed, checks_total, the accuracy metrics (every
// check metric of the sweep's scenarios and grid.*), particles.* and timing_ms.*) and
// DIR/report.html (trade-off plots of each accuracy metric against tracker ms per frame, one
// curve per swept parameter with mean and standard deviation over the seeds and the other
// parameters' values; the seed-paper versus journal model table when tracker.model is swept).
// Throws ScenarioError when `dir` holds no sweep, std::runtime_error when gnuplot fails.
MergeSummary merge_sweep(const std::filesystem::path& dir);

}  // namespace pgt::eval
