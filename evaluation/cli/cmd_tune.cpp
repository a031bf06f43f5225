// pgt tune: a seeded parameter search (pagmo's CMA-ES or NSGA-II), locally (-j N) or one generation
// at a time as a Slurm job array (--plan, --point, --merge).

#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <limits>
#include <sstream>

#include "evaluation/cli/arguments.h"
#include "evaluation/cli/commands.h"
#include "evaluation/io/text_tools.h"
#include "evaluation/sweep/sweep.h"
#include "evaluation/tune/tune.h"

namespace pgt::eval {
namespace fs = std::filesystem;

const char* const kTuneUsage =
    "usage: pgt tune SCENARIO_DIR... --space FILE --out DIR [--budget N] [--population N] [--seeds A-B|A,B,...]\n"
    "                [-j N] [--frames N] [--params FILE]... [--set KEY=VALUE]... [--seed S]\n"
    "                [--cache DIR | --no-cache] [--plan FILE]\n"
    "       pgt tune --plan FILE --point I [-j N]   run trial I of a plan (a Slurm array task)\n"
    "       pgt tune --plan FILE --count            print the number of trials in the plan\n"
    "       pgt tune --merge DIR [--plan FILE]      outputs from the finished trials; the next generation's\n"
    "                                               plan into FILE (default DIR/plan.json)\n"
    "Searches the space file's parameters (docs/tuning.md) for the lowest objective: CMA-ES (pagmo) for one\n"
    "objective, NSGA-II for two (second_objective:). Each trial runs every scenario at every seed as a\n"
    "`pgt run --no-report` (N at a time, -j) under DIR/trials/<n>; trial 0 is the defaults. --budget: search\n"
    "trials (default 40), in whole generations of --population (default from the number of parameters).\n"
    "--seed: the search's seed (default 1). Rerun the same command to resume; a larger --budget continues.\n"
    "Writes DIR/trials.csv, DIR/best.yaml (for --params), DIR/pareto.csv (two objectives), DIR/report.html.\n"
    "Exit 0: finished with a feasible trial; 1: finished, no trial feasible; 2: bad input, or a trial could\n"
    "not finish (rerun to retry it).\n";

namespace {

std::string describe(const Trial& t) {
  std::ostringstream s;
  if (t.number == 0) return "trial 0 (the defaults)";
  s << "trial " << t.number << " (generation " << t.generation << ":";
  for (const auto& [k, v] : t.params) s << " " << k << "=" << v;
  s << ")";
  return s.str();
}

std::string outcome(const TrialResult& r) {
  std::ostringstream s;
  s << "objective " << (std::isfinite(r.total) ? format("%.6g", r.total) : std::string("-"));
  if (std::isfinite(r.second)) s << ", second " << format("%.6g", r.second);
  s << (r.feasible ? ", feasible" : ", infeasible: " + r.reason) << " (" << format("%.0f", r.seconds) << " s)";
  return s.str();
}

// The runs of a trial as one line on a terminal.
std::function<void(const PointEvent&)> point_progress(const Trial& trial) {
  if (!stderr_is_tty()) return {};
  return [number = trial.number](const PointEvent& e) {
    std::cerr << "\r\033[Ktrial " << number << ": " << e.done << "/" << e.total << " runs done, " << e.running
              << " running" << std::flush;
  };
}
void end_progress() {
  if (stderr_is_tty()) std::cerr << "\r\033[K" << std::flush;
}

// Prints the outputs' summary; returns 0 with a feasible best, 1 without.
int report(const Tuning& tuning, const TuneState& state, const TuneOutputs& out) {
  int search = 0;
  for (const auto& r : state.finished) search += r.trial.number > 0 ? 1 : 0;
  std::cout << "tune " << tuning.id << ": " << search << " search trials finished";
  if (!state.complete()) std::cout << ", " << state.pending.size() << " to run in generation " << state.generation;
  else if (state.stopped) std::cout << ", the search stopped on its own after " << state.generations_done << " generations";
  std::cout << "\n";
  for (const auto& r : state.finished)
    if (r.trial.number == 0) std::cout << "defaults: " << outcome(r) << "\n";
  if (out.best_trial) {
    std::cout << "best: " << describe(out.best_trial->trial) << ": " << outcome(*out.best_trial) << "\n";
  } else {
    std::cout << "no feasible search trial\n";
  }
  std::cout << "outputs: " << out.csv.string();
  if (!out.best.empty()) std::cout << ", " << out.best.string();
  if (!out.pareto.empty()) std::cout << ", " << out.pareto.string();
  std::cout << ", " << out.report.string() << "\n";
  return out.best_trial ? 0 : 1;
}

}  // namespace

int tune_command(const std::vector<std::string>& args) {
  TuneSpec spec;
  std::string plan_file, merge_dir, out, space_file;
  std::optional<int> point, jobs, budget, population;
  std::optional<std::uint64_t> seed;
  std::vector<std::string> params_files;
  std::vector<Setting> sets;
  std::optional<std::string> cache;
  bool count = false, no_cache = false, seeds_given = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> const std::string& {
      if (i + 1 >= args.size()) throw UsageError(a + " needs a value");
      return args[++i];
    };
    if (a == "--help" || a == "-h") {
      std::cout << kTuneUsage;
      return 0;
    } else if (a == "--space") space_file = value();
    else if (a == "--seeds") {
      if (seeds_given) throw UsageError("--seeds given twice");
      spec.seeds = parse_seeds(value());
      seeds_given = true;
    } else if (a == "--frames") spec.frames = parse_frames(a, value());
    else if (a == "--budget") budget = parse_int(a, value(), 1);
    else if (a == "--population") population = parse_int(a, value(), 1);
    else if (a == "--seed") seed = parse_seed(a, value());
    else if (a == "--params") params_files.push_back(value());
    else if (a == "--set") sets.push_back(parse_set(value()));
    else if (a == "--out") out = value();
    else if (a == "-j" || a == "--jobs") jobs = parse_int(a, value(), 1);
    else if (a == "--plan") plan_file = value();
    else if (a == "--point") point = parse_int(a, value(), 0);
    else if (a == "--count") count = true;
    else if (a == "--cache") cache = value();
    else if (a == "--no-cache") no_cache = true;
    else if (a == "--merge") merge_dir = value();
    else if (!a.empty() && a[0] == '-') throw UsageError("unknown option '" + a + "'");
    else spec.scenarios.emplace_back(a);
  }
  if (cache && no_cache) throw UsageError("--cache DIR and --no-cache exclude each other");
  if (seed && *seed > std::numeric_limits<std::uint32_t>::max())
    throw UsageError("--seed: the search's seed must be below 2^32");
  const bool defines_tuning = !spec.scenarios.empty() || !space_file.empty() || seeds_given || spec.frames || budget ||
                              population || seed || !params_files.empty() || !sets.empty();

  if (!merge_dir.empty()) {
    if (defines_tuning || point || count || jobs || !out.empty() || cache || no_cache)
      throw UsageError("--merge DIR takes only --plan FILE besides");
    const Tuning tuning = read_tuning(merge_dir);
    const TuneState state = scan_tuning(tuning);
    const TuneOutputs outputs = write_tune_outputs(tuning, state);
    const fs::path next = plan_file.empty() ? tuning.spec.out / "plan.json" : fs::path(plan_file);
    write_text_file(next, tune_plan_json(tuning, state));
    const int code = report(tuning, state, outputs);
    if (state.complete()) std::cout << "the tuning is complete: " << next.string() << " holds no trial\n";
    else
      std::cout << next.string() << ": " << state.pending.size() << " trials (generation " << state.generation
                << "); run them with: sbatch --array=0-" << state.pending.size() - 1
                << " scripts/slurm/tune_trial.sbatch " << next.string() << "\n";
    return state.complete() ? code : 0;
  }

  if (!plan_file.empty() && !defines_tuning) {
    if (point.has_value() == count) throw UsageError("--plan FILE alone needs --point I or --count");
    if (!out.empty()) throw UsageError("--out goes with a whole tuning; the plan names its folder");
    const TunePlan plan = read_tune_plan(plan_file);
    if (count) {
      if (jobs || cache || no_cache) throw UsageError("--count takes no other option");
      std::cout << plan.trials.size() << "\n";
      return 0;
    }
    if (*point >= static_cast<int>(plan.trials.size()))
      throw ScenarioError("--point " + std::to_string(*point) + ": out of range, the plan has " +
                          (plan.trials.empty() ? std::string("no trials") : "trials 0-" + std::to_string(plan.trials.size() - 1)));
    const Trial& trial = plan.trials[*point];
    if (const auto done = finished_trial(plan.tuning, trial)) {
      std::cout << describe(trial) << ": already finished: " << outcome(*done) << "\n";
      return 0;
    }
    TrialRunOptions options;
    options.jobs = jobs.value_or(1);
    options.run_args = child_cache_args(cache, no_cache, plan.tuning.spec.out);
    options.on_event = point_progress(trial);
    const auto result = run_trial(plan.tuning, trial, options);
    end_progress();
    if (!result) {
      std::cout << describe(trial) << ": not finished (a run was killed); rerun this task\n";
      return 2;
    }
    std::cout << describe(trial) << ": " << outcome(*result) << "\n";
    return 0;
  }

  if (point || count) throw UsageError("--point and --count go with --plan FILE alone (no scenarios)");
  if (spec.scenarios.empty()) throw UsageError("give at least one SCENARIO_DIR");
  if (space_file.empty()) throw UsageError("--space FILE is required");
  if (out.empty()) throw UsageError("--out DIR is required");
  spec.space = read_space_file(space_file);
  // --params files first, each in file order, then --set in command-line order.
  for (const auto& file : params_files)
    for (auto& setting : read_params_file(file)) spec.sets.push_back(std::move(setting));
  spec.sets.insert(spec.sets.end(), sets.begin(), sets.end());
  if (budget) spec.budget = *budget;
  spec.population = population;
  if (seed) spec.seed = static_cast<std::uint32_t>(*seed);
  spec.out = out;
  const Tuning tuning = make_tuning(spec);
  claim_tune_folder(tuning);

  if (!plan_file.empty()) {
    if (jobs) throw UsageError("-j goes with a local tuning or --point; --plan only writes the plan");
    const TuneState state = scan_tuning(tuning);
    write_text_file(plan_file, tune_plan_json(tuning, state));
    std::cout << plan_file << ": " << state.pending.size() << " trials (generation " << state.generation << ") of tuning "
              << tuning.id << " into " << tuning.spec.out.string() << "\n";
    if (!state.pending.empty())
      std::cout << "run them with: sbatch --array=0-" << state.pending.size() - 1 << " scripts/slurm/tune_trial.sbatch "
                << plan_file << "\nthen: pgt tune --merge " << tuning.spec.out.string() << " --plan " << plan_file
                << " (writes the next generation's plan), or the whole loop: scripts/slurm/tune.sbatch\n";
    return 0;
  }

  TrialRunOptions options;
  options.jobs = jobs.value_or(1);
  options.run_args = child_cache_args(cache, no_cache, tuning.spec.out);
  std::cout << "tune " << tuning.id << ": " << tuning.generations() << " generations of " << tuning.search.population
            << " trials, " << (tuning.search.objectives == 1 ? "CMA-ES" : "NSGA-II") << ", "
            << tuning.scenario_names.size() << " scenario(s) x "
            << (tuning.spec.seeds.empty() ? std::string("their own seed") : std::to_string(tuning.spec.seeds.size()) + " seed(s)")
            << " per trial, into " << tuning.spec.out.string() << std::endl;
  TuneState state = scan_tuning(tuning);
  int unfinished = 0;
  while (!state.complete()) {
    const int generation = state.generation;
    for (const Trial& trial : state.pending) {
      options.on_event = point_progress(trial);
      const auto result = run_trial(tuning, trial, options);
      end_progress();
      if (!result) {
        ++unfinished;
        std::cout << describe(trial) << ": not finished (a run was killed)" << std::endl;
        continue;
      }
      std::cout << describe(trial) << ": " << outcome(*result) << std::endl;
    }
    state = scan_tuning(tuning);
    write_tune_outputs(tuning, state);  // after every generation: a killed tuning leaves its results so far
    if (unfinished > 0 || (!state.complete() && state.generation == generation && generation > 0)) break;
  }
  const TuneOutputs outputs = write_tune_outputs(tuning, state);
  const int code = report(tuning, state, outputs);
  if (!state.complete()) {
    std::cout << "not finished: rerun the same command to resume\n";
    return 2;
  }
  return code;
}

}  // namespace pgt::eval
