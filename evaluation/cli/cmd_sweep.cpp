// pgt sweep: parameter sweeps, locally (-j N) or split into points for a Slurm job array.

#include <chrono>
#include <iomanip>
#include <cstdlib>
#include <iostream>
#include <sstream>

#include "evaluation/cli/arguments.h"
#include "evaluation/cli/commands.h"
#include "evaluation/report/report.h"
#include "evaluation/scenario/scenario.h"
#include "evaluation/sweep/sweep.h"

namespace pgt::eval {
namespace fs = std::filesystem;

const char* const kSweepUsage =
    "usage: pgt sweep SCENARIO_DIR... --param KEY=V1,V2,... [--param ...] [--seeds A-B|A,B,...] --out DIR\n"
    "                 [--frames N] [--params FILE]... [--set KEY=VALUE]... [-j N] [--plan FILE]\n"
    "                 [--cache DIR | --no-cache] [--markdown FILE]\n"
    "       pgt sweep --plan FILE --point I [--out DIR]     run point I of a plan (a Slurm array task)\n"
    "       pgt sweep --plan FILE --count                   print the number of points\n"
    "       pgt sweep --merge DIR                           sweep.csv and report.html from the finished points\n"
    "Runs every combination of scenario x parameter values x seed as a `pgt run --no-report` into\n"
    "DIR/points/<i>, N at a time (-j, default 1), skipping points already finished in DIR, then writes\n"
    "DIR/sweep.csv, DIR/report.html and DIR/sweep.md (per scenario, a column per value of the first --param;\n"
    "--markdown FILE writes it there too). With --plan FILE and scenarios, writes the plan and runs nothing.\n"
    "Exit 0: every point ran and passed its checks; 1: every point ran, some check failed;\n"
    "2: bad input, or a point could not run (rerun the same command to retry it).\n";

namespace {

std::string describe(const SweepPoint& p) {
  std::ostringstream s;
  s << "point " << p.index << " (" << p.scenario_name;
  for (const auto& [k, v] : p.params) s << " " << k << "=" << v;
  if (p.seed) s << " seed " << *p.seed;
  s << ")";
  return s.str();
}

// One line on a terminal, rewritten on every event; failures always get a line of their own.
struct Progress {
  bool tty = stderr_is_tty();
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  int ran = 0;
  double ran_seconds = 0;
  int jobs = 1;

  void operator()(const PointEvent& e) {
    if (e.kind == PointEvent::Kind::finished || e.kind == PointEvent::Kind::failed) {
      ++ran;
      ran_seconds += e.seconds;
    }
    if (e.kind == PointEvent::Kind::failed) {
      if (tty) std::cerr << "\r\033[K";
      std::cerr << "pgt sweep: " << describe(*e.point) << " failed (exit " << e.exit_code << "), see its run.log\n";
    }
    if (!tty) return;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::cerr << "\r\033[Ksweep: " << e.done << "/" << e.total << " done";
    if (e.failed) std::cerr << ", " << e.failed << " failed";
    std::cerr << ", " << e.running << " running, " << std::fixed << std::setprecision(0) << elapsed << " s";
    if (ran > 0 && e.done < e.total)
      std::cerr << ", about " << (ran_seconds / ran) * (e.total - e.done) / jobs << " s left";
    std::cerr << std::flush;
  }
  void end() const {
    if (tty) std::cerr << "\n";
  }
};

int merge_and_report(const fs::path& dir, int failed_to_run, const std::optional<std::string>& markdown = std::nullopt) {
  const MergeSummary m = merge_sweep(dir);
  if (markdown && !m.markdown.empty()) write_text_file(*markdown, read_file(m.markdown));
  std::cout << "sweep: " << m.finished << " of " << m.points << " points finished";
  if (!m.unfinished.empty()) {
    std::cout << "; not finished:";
    for (std::size_t i = 0; i < m.unfinished.size() && i < 20; ++i) std::cout << " " << m.unfinished[i];
    if (m.unfinished.size() > 20) std::cout << " ...";
  }
  std::cout << "\noutputs: " << m.csv.string() << ", " << m.report.string()
            << (m.markdown.empty() ? std::string() : ", " + m.markdown.string()) << "\n";
  if (failed_to_run > 0 || !m.unfinished.empty()) return 2;
  return m.checks_pass ? 0 : 1;
}

}  // namespace

int sweep_command(const std::vector<std::string>& args) {
  SweepSpec spec;
  std::string plan_file, merge_dir, out;
  std::optional<int> point, jobs;
  std::vector<std::string> params_files;
  std::vector<Setting> sets;
  std::optional<std::string> cache, markdown;
  bool count = false, no_cache = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> const std::string& {
      if (i + 1 >= args.size()) throw UsageError(a + " needs a value");
      return args[++i];
    };
    if (a == "--help" || a == "-h") {
      std::cout << kSweepUsage;
      return 0;
    } else if (a == "--param") spec.parameters.push_back(parse_sweep_parameter(value()));
    else if (a == "--seeds") {
      if (!spec.seeds.empty()) throw UsageError("--seeds given twice");
      spec.seeds = parse_seeds(value());
    } else if (a == "--frames") spec.frames = parse_frames(a, value());
    else if (a == "--params") params_files.push_back(value());
    else if (a == "--set") sets.push_back(parse_set(value()));
    else if (a == "--out") out = value();
    else if (a == "-j" || a == "--jobs") jobs = parse_int(a, value(), 1);
    else if (a == "--plan") plan_file = value();
    else if (a == "--point") point = parse_int(a, value(), 0);
    else if (a == "--count") count = true;
    else if (a == "--markdown") markdown = value();
    else if (a == "--cache") cache = value();
    else if (a == "--no-cache") no_cache = true;
    else if (a == "--merge") merge_dir = value();
    else if (!a.empty() && a[0] == '-') throw UsageError("unknown option '" + a + "'");
    else spec.scenarios.emplace_back(a);
  }
  // --params files first, each in file order, then --set in command-line order.
  for (const auto& file : params_files)
    for (auto& setting : read_params_file(file)) spec.sets.push_back(std::move(setting));
  spec.sets.insert(spec.sets.end(), sets.begin(), sets.end());
  const bool defines_sweep = !spec.scenarios.empty() || !spec.parameters.empty() || !spec.seeds.empty() ||
                             spec.frames || !spec.sets.empty();

  if (cache && no_cache) throw UsageError("--cache DIR and --no-cache exclude each other");
  if (!merge_dir.empty()) {
    if (defines_sweep || !plan_file.empty() || point || count || jobs || !out.empty() || cache || no_cache)
      throw UsageError("--merge DIR takes no other arguments");
    return merge_and_report(merge_dir, 0, markdown);
  }

  if (!plan_file.empty() && !defines_sweep) {
    // A plan written before: run one of its points, or count them.
    if (jobs) throw UsageError("-j goes with a whole sweep, not with --point");
    if (point.has_value() == count) throw UsageError("--plan FILE alone needs --point I or --count");
    const SweepPlan plan = read_plan(plan_file, out.empty() ? fs::path() : fs::absolute(out));
    if (count) {
      std::cout << plan.points.size() << "\n";
      return 0;
    }
    if (*point >= static_cast<int>(plan.points.size()))
      throw ScenarioError("--point " + std::to_string(*point) + ": out of range, the plan has points 0-" +
                          std::to_string(plan.points.size() - 1));
    claim_sweep_folder(plan);
    SweepRunOptions options;
    options.run_args = child_cache_args(cache, no_cache, plan.spec.out);
    Progress progress;
    options.on_event = [&](const PointEvent& e) { progress(e); };
    const SweepRunSummary s = run_sweep(plan, options, {*point});
    progress.end();
    const SweepPoint& p = plan.points[*point];
    std::cout << describe(p) << ": " << (s.skipped ? "already finished" : s.failed ? "failed" : "finished") << " in "
              << point_dir(plan, *point).string() << "\n";
    // The point's own exit code (1: one of its checks failed); 2 when it could not run.
    return point_exit_code(plan, p).value_or(2);
  }

  if (point || count) throw UsageError("--point and --count go with --plan FILE alone (no scenarios)");
  if (spec.scenarios.empty()) throw UsageError("give at least one SCENARIO_DIR");
  if (out.empty()) throw UsageError("--out DIR is required");
  spec.out = out;
  const SweepPlan plan = make_plan(spec);
  claim_sweep_folder(plan);
  if (!plan_file.empty()) {
    if (jobs) throw UsageError("-j goes with a local sweep; --plan only writes the plan");
    write_text_file(plan_file, plan_json(plan));
    std::cout << plan_file << ": " << plan.points.size() << " points, sweep " << plan.id << " into "
              << plan.spec.out.string() << "\nrun them with: sbatch --array=0-" << plan.points.size() - 1
              << " scripts/slurm/sweep_array.sbatch " << plan_file << "\nthen: pgt sweep --merge "
              << plan.spec.out.string() << "\n";
    return 0;
  }
  SweepRunOptions options;
  options.jobs = jobs.value_or(1);
  options.run_args = child_cache_args(cache, no_cache, plan.spec.out);
  Progress progress;
  progress.jobs = options.jobs;
  options.on_event = [&](const PointEvent& e) { progress(e); };
  const SweepRunSummary s = run_sweep(plan, options);
  progress.end();
  std::cout << "sweep " << plan.id << ": " << s.ran << " points run, " << s.skipped << " already finished, "
            << s.failed << " failed\n";
  return merge_and_report(plan.spec.out, s.failed, markdown);
}

}  // namespace pgt::eval
