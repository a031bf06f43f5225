// pgt tune end to end with the real pgt binary (PGT_BINARY_DIR/pgt) on short runs (10-40 frames,
// the sensor cache shared by the tests): a problem whose optimum a sweep finds first, seeded trials,
// resuming a killed tuning, plan/point/merge with two objectives, and the trial judge on its own.
#include <gtest/gtest.h>

#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "evaluation/io/process.h"
#include "evaluation/scenario/scenario.h"
#include "evaluation/tune/tune.h"
#include "tests/evaluation/test_files.h"

namespace pgt::eval {
namespace {

namespace fs = std::filesystem;
const fs::path kScenarios = fs::path(PGT_SOURCE_DIR) / "scenarios";
const fs::path kPgt = fs::path(PGT_BINARY_DIR) / "pgt";
// One sensor cache for every test here: the stages before the tracker are recorded once.
const fs::path kCache = fs::path(PGT_BINARY_DIR) / "test_tmp" / "tune_cache";

fs::path out_dir(const std::string& name) { return testing::scratch_dir("tune", name); }

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}
std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream in(line);
  for (std::string f; std::getline(in, f, ',');) out.push_back(f);
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}
// A CSV (no quoted fields in these) as rows of named columns.
std::vector<std::map<std::string, std::string>> read_csv(const fs::path& file) {
  const auto all = lines(testing::read_text(file));
  std::vector<std::map<std::string, std::string>> rows;
  if (all.empty()) return rows;
  const auto header = fields(all[0]);
  for (std::size_t r = 1; r < all.size(); ++r) {
    const auto values = fields(all[r]);
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < header.size() && i < values.size(); ++i) row[header[i]] = values[i];
    rows.push_back(std::move(row));
  }
  return rows;
}

// Runs `pgt ARGS...` to the end; its output in DIR/../<name>.log. Returns the exit code.
int pgt(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<std::string> argv = {kPgt.string()};
  argv.insert(argv.end(), args.begin(), args.end());
  fs::create_directories(log.parent_path());
  return wait_process(spawn_process({argv, log, log}));
}

fs::path write_file(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  std::ofstream(file) << text;
  return file;
}

const char* const kDiffusionSpace = R"(parameters:
  tracker.velocity_diffusion_mps_per_sqrt_s: { min: 0.1, max: 6.0, scale: log }
objective:
  - { metric: follow_leader/grid.velocity_rmse_mps, weight: 1 }
)";

// A problem with a known optimum: on 40 frames of follow_leader, grid.velocity_rmse_mps against the
// velocity diffusion Q has one clear minimum (too little diffusion: the particles cannot follow the
// leader's ramp; too much: the cell speeds scatter). A sweep finds it on a log grid first; CMA-ES,
// with 15 trials, must end within one grid step of it.
TEST(Tune, FindsTheOptimumASweepFinds) {
  const fs::path dir = out_dir("known_optimum");
  const std::vector<std::string> grid = {"0.1", "0.25", "0.6", "1.5", "4"};
  std::string values;
  for (const auto& v : grid) values += (values.empty() ? "" : ",") + v;
  // Exit 1 (a check failed on 40 frames) is a result, not an error.
  ASSERT_LE(pgt({"sweep", (kScenarios / "follow_leader").string(), "--param",
                 "tracker.velocity_diffusion_mps_per_sqrt_s=" + values, "--frames", "40", "--out",
                 (dir / "sweep").string(), "--cache", kCache.string(), "-j", "2"},
                dir / "sweep.log"),
            1)
      << testing::read_text(dir / "sweep.log");
  const auto sweep = read_csv(dir / "sweep" / "sweep.csv");
  ASSERT_EQ(sweep.size(), grid.size());
  std::size_t argmin = 0;
  for (std::size_t i = 0; i < sweep.size(); ++i)
    if (std::stod(sweep[i].at("grid.velocity_rmse_mps")) < std::stod(sweep[argmin].at("grid.velocity_rmse_mps"))) argmin = i;
  ASSERT_GT(argmin, 0u) << "the sweep's minimum is at the range's end: not an interior optimum";
  ASSERT_LT(argmin, grid.size() - 1) << "the sweep's minimum is at the range's end: not an interior optimum";

  const fs::path space = write_file(dir / "space.yaml", kDiffusionSpace);
  ASSERT_EQ(pgt({"tune", (kScenarios / "follow_leader").string(), "--space", space.string(), "--frames", "40", "--budget",
                 "15", "--out", (dir / "tune").string(), "--cache", kCache.string(), "-j", "2"},
                dir / "tune.log"),
            0)
      << testing::read_text(dir / "tune.log");
  const auto trials = read_csv(dir / "tune" / "trials.csv");
  ASSERT_EQ(trials.size(), 16u);  // the defaults and 3 generations of 5
  // best.yaml works as a --params file, and holds the best trial's value.
  const auto best = read_params_file(dir / "tune" / "best.yaml");
  ASSERT_EQ(best.size(), 1u);
  EXPECT_EQ(best[0].key, "tracker.velocity_diffusion_mps_per_sqrt_s");
  const double value = std::stod(best[0].value);
  EXPECT_GE(value, std::stod(grid[argmin - 1])) << "sweep optimum " << grid[argmin];
  EXPECT_LE(value, std::stod(grid[argmin + 1])) << "sweep optimum " << grid[argmin];
  double lowest = 1e9;
  std::string lowest_value;
  for (const auto& t : trials)
    if (t.at("trial") != "0" && std::stod(t.at("objective")) < lowest)
      lowest = std::stod(t.at("objective")), lowest_value = t.at("tracker.velocity_diffusion_mps_per_sqrt_s");
  EXPECT_EQ(best[0].value, lowest_value);
  const std::string report = testing::read_text(dir / "tune" / "report.html");
  EXPECT_NE(report.find("data:image/png;base64"), std::string::npos);
  EXPECT_NE(report.find("Best trial against the defaults"), std::string::npos);
}

const char* const kTwoParameterSpace = R"(parameters:
  tracker.velocity_diffusion_mps_per_sqrt_s: { min: 0.2, max: 4.0, scale: log }
  tracker.particles_per_cell: { min: 10, max: 60, type: int }
objective:
  - { metric: follow_leader/grid.velocity_rmse_mps, weight: 1 }
constraints:
  - { metric: follow_leader/grid.dynamic_tpr, min: 0.5 }
)";

std::vector<std::string> tune_args(const fs::path& space, const fs::path& out, const std::string& seed) {
  return {"tune", (kScenarios / "follow_leader").string(), "--space", space.string(), "--frames", "10", "--budget", "12",
          "--seed", seed, "--out", out.string(), "--cache", kCache.string()};
}

// The parameters of every trial, in order, as one text.
std::string trial_parameters(const fs::path& csv) {
  std::string out;
  for (const auto& t : read_csv(csv))
    out += t.at("trial") + " " + t.at("tracker.velocity_diffusion_mps_per_sqrt_s") + " " + t.at("tracker.particles_per_cell") + "\n";
  return out;
}

// Same command, same trials; a killed tuning rerun continues from its finished trials and ends with
// the same trials as one that ran through; another tuning's folder is refused.
TEST(Tune, SeededAndResumable) {
  const fs::path dir = out_dir("resume");
  const fs::path space = write_file(dir / "space.yaml", kTwoParameterSpace);
  // The plan alone (nothing runs): the same seed gives the same first generation, another seed another.
  ASSERT_EQ(pgt({"tune", (kScenarios / "follow_leader").string(), "--space", space.string(), "--out",
                 (dir / "plan_a").string(), "--seed", "5", "--plan", (dir / "a.json").string()},
                dir / "plan_a.log"),
            0);
  ASSERT_EQ(pgt({"tune", (kScenarios / "follow_leader").string(), "--space", space.string(), "--out",
                 (dir / "plan_b").string(), "--seed", "5", "--plan", (dir / "b.json").string()},
                dir / "plan_b.log"),
            0);
  ASSERT_EQ(pgt({"tune", (kScenarios / "follow_leader").string(), "--space", space.string(), "--out",
                 (dir / "plan_c").string(), "--seed", "6", "--plan", (dir / "c.json").string()},
                dir / "plan_c.log"),
            0);
  const TunePlan a = read_tune_plan(dir / "a.json"), b = read_tune_plan(dir / "b.json"), c = read_tune_plan(dir / "c.json");
  ASSERT_EQ(a.trials.size(), 7u);  // the defaults and a generation of 6 (4 + floor(3 ln 2))
  for (std::size_t i = 0; i < a.trials.size(); ++i) {
    EXPECT_EQ(a.trials[i].x, b.trials[i].x);
    EXPECT_EQ(a.trials[i].params, b.trials[i].params);
  }
  EXPECT_NE(a.trials[1].x, c.trials[1].x);

  // Uninterrupted, then killed after its third trial and rerun twice into another folder.
  const fs::path whole = dir / "whole", killed = dir / "killed";
  ASSERT_EQ(pgt(tune_args(space, whole, "5"), dir / "whole.log"), 0) << testing::read_text(dir / "whole.log");
  std::vector<std::string> argv = {kPgt.string()};
  for (const auto& s : tune_args(space, killed, "5")) argv.push_back(s);
  const pid_t pid = spawn_process({argv, dir / "killed.log", dir / "killed.log"});
  // Poll for the fourth judged trial (no timing: whatever the machine's speed), then SIGTERM.
  while (!fs::exists(killed / "trials" / "3" / "trial.json") && !poll_process(pid))
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ::kill(pid, SIGTERM);
  const int killed_code = wait_process(pid);
  ASSERT_NE(killed_code, 0) << "the tuning ended before it was killed: " << testing::read_text(dir / "killed.log");
  ASSERT_FALSE(fs::exists(killed / "trials.csv") && read_csv(killed / "trials.csv").size() == 13u);
  ASSERT_EQ(pgt(tune_args(space, killed, "5"), dir / "resumed.log"), 0) << testing::read_text(dir / "resumed.log");
  const std::string resumed_log = testing::read_text(dir / "resumed.log");
  EXPECT_EQ(resumed_log.find("trial 1 "), std::string::npos) << "trial 1 ran again:\n" << resumed_log;
  EXPECT_EQ(trial_parameters(killed / "trials.csv"), trial_parameters(whole / "trials.csv"));
  EXPECT_EQ(read_csv(whole / "trials.csv").size(), 13u);  // the defaults and 2 generations of 6
  // The objective of each trial is the same too: the runs are seeded.
  const auto w = read_csv(whole / "trials.csv"), k = read_csv(killed / "trials.csv");
  for (std::size_t i = 0; i < w.size(); ++i) EXPECT_EQ(w[i].at("objective"), k[i].at("objective")) << "trial " << i;

  // Rerunning a complete tuning runs nothing; another seed into the same folder is refused, one line.
  ASSERT_EQ(pgt(tune_args(space, whole, "5"), dir / "again.log"), 0);
  for (const auto& line : lines(testing::read_text(dir / "again.log"))) EXPECT_NE(line.rfind("trial ", 0), 0u) << line;
  ASSERT_EQ(pgt(tune_args(space, whole, "6"), dir / "other.log"), 2);
  const auto other = lines(testing::read_text(dir / "other.log"));
  ASSERT_EQ(other.size(), 1u);
  EXPECT_NE(other[0].find("holds tuning"), std::string::npos) << other[0];
}

// The Slurm split without Slurm: --plan, each --point, --merge (the next plan), with two objectives
// (NSGA-II, a Pareto front).
TEST(Tune, PlanPointMergeWithTwoObjectives) {
  const fs::path dir = out_dir("plan_point_merge");
  const fs::path space = write_file(dir / "space.yaml", R"(parameters:
  tracker.particles_per_cell: { min: 5, max: 60, type: int }
objective:
  - { metric: follow_leader/grid.velocity_rmse_mps }
second_objective: particles.mean
)");
  const fs::path out = dir / "tune", plan = dir / "plan.json";
  ASSERT_EQ(pgt({"tune", (kScenarios / "follow_leader").string(), "--space", space.string(), "--frames", "10", "--budget",
                 "8", "--out", out.string(), "--plan", plan.string(), "--cache", kCache.string()},
                dir / "plan.log"),
            0)
      << testing::read_text(dir / "plan.log");
  ASSERT_EQ(read_tune_plan(plan).trials.size(), 9u);  // the defaults and NSGA-II's 8
  for (int i = 0; i < 9; ++i)
    ASSERT_EQ(pgt({"tune", "--plan", plan.string(), "--point", std::to_string(i), "--cache", kCache.string()},
                  dir / ("point_" + std::to_string(i) + ".log")),
              0)
        << testing::read_text(dir / ("point_" + std::to_string(i) + ".log"));
  // A point already finished returns at once.
  ASSERT_EQ(pgt({"tune", "--plan", plan.string(), "--point", "3"}, dir / "point_again.log"), 0);
  EXPECT_NE(testing::read_text(dir / "point_again.log").find("already finished"), std::string::npos);
  ASSERT_EQ(pgt({"tune", "--merge", out.string()}, dir / "merge.log"), 0) << testing::read_text(dir / "merge.log");
  EXPECT_EQ(read_tune_plan(out / "plan.json").trials.size(), 0u);  // budget 8: one generation, complete
  EXPECT_EQ(read_csv(out / "trials.csv").size(), 9u);
  const auto front = read_csv(out / "pareto.csv");
  ASSERT_FALSE(front.empty());
  // The front is sorted by objective and trades it against particles.mean: the second falls as it rises.
  for (std::size_t i = 1; i < front.size(); ++i) {
    EXPECT_GE(std::stod(front[i].at("objective")), std::stod(front[i - 1].at("objective")));
    EXPECT_LE(std::stod(front[i].at("particles.mean")), std::stod(front[i - 1].at("particles.mean")));
  }
  EXPECT_TRUE(fs::exists(out / "best.yaml"));
  EXPECT_NE(testing::read_text(out / "report.html").find("Pareto front"), std::string::npos);

  // A larger budget continues the same tuning: the next plan is generation 2.
  ASSERT_EQ(pgt({"tune", (kScenarios / "follow_leader").string(), "--space", space.string(), "--frames", "10", "--budget",
                 "16", "--out", out.string(), "--plan", plan.string()},
                dir / "plan2.log"),
            0);
  const TunePlan next = read_tune_plan(plan);
  ASSERT_EQ(next.trials.size(), 8u);
  EXPECT_EQ(next.trials[0].generation, 2);
  EXPECT_EQ(next.trials[0].number, 9);
}

// Bad input: exit 2, one line on stderr naming the file, key and line, and nothing written.
TEST(Tune, BadInputIsOneLineAndWritesNothing) {
  const fs::path dir = out_dir("bad_input");
  const fs::path good = write_file(dir / "good.yaml", kDiffusionSpace);
  const fs::path unknown_key = write_file(dir / "unknown_key.yaml", R"(parameters:
  tracker.velocity_diffusion_mps_per_sqrt_s: { min: 0.1, max: 6.0, scale: log }
  tracker.no_such_key: { min: 1, max: 2 }
objective:
  - { metric: follow_leader/grid.velocity_rmse_mps }
)");
  const fs::path other_scenario = write_file(dir / "other_scenario.yaml", R"(parameters:
  tracker.velocity_diffusion_mps_per_sqrt_s: { min: 0.1, max: 6.0, scale: log }
objective:
  - { metric: urban_mixed/grid.velocity_rmse_mps }
)");
  const std::string fl = (kScenarios / "follow_leader").string(), out = (dir / "out").string();
  struct Case {
    std::vector<std::string> args;
    std::string expected;  // the whole line starts with "pgt tune: error: " and this
  };
  const std::vector<Case> cases = {
      {{"tune", fl, "--space", unknown_key.string(), "--out", out}, unknown_key.string() + ":3: tracker.no_such_key: "},
      {{"tune", fl, "--space", other_scenario.string(), "--out", out},
       other_scenario.string() + ":4: objective.metric: 'urban_mixed/grid.velocity_rmse_mps': no scenario named 'urban_mixed'"},
      {{"tune", fl, "--space", (dir / "missing.yaml").string(), "--out", out}, (dir / "missing.yaml").string() + ": no such file"},
      {{"tune", fl, "--space", good.string(), "--budget", "3", "--out", out}, "--budget 3: less than one generation of 5 trials"},
      {{"tune", fl, "--space", good.string(), "--population", "4", "--out", out}, "--population 4: CMA-ES needs at least 5"},
      {{"tune", fl, "--space", good.string(), "--set", "tracker.particles_per_cell=0", "--out", out}, "--set tracker.particles_per_cell: "},
      {{"tune", "--merge", dir.string()}, dir.string() + ": no tune.json, not a tuning folder"},
  };
  for (const auto& c : cases) {
    std::vector<std::string> argv = {kPgt.string()};
    argv.insert(argv.end(), c.args.begin(), c.args.end());
    const int code = wait_process(spawn_process({argv, dir / "stdout.log", dir / "stderr.log"}));
    const auto err = lines(testing::read_text(dir / "stderr.log"));
    EXPECT_EQ(code, 2) << c.expected;
    ASSERT_EQ(err.size(), 1u) << c.expected << "\n" << testing::read_text(dir / "stderr.log");
    EXPECT_EQ(err[0].rfind("pgt tune: error: " + c.expected, 0), 0u) << err[0];
    EXPECT_FALSE(fs::exists(out)) << "written despite the error: " << c.expected;
  }
}

// The judge on its own: medians over seeds, a missing metric, a broken constraint.
TEST(Tune, JudgesTrialsFromTheirRuns) {
  TuneSpec spec;
  spec.scenarios = {kScenarios / "follow_leader", kScenarios / "crossing_135"};
  spec.space = parse_space(R"(parameters:
  tracker.likelihood_floor: { min: 0.01, max: 0.2 }
objective:
  - { metric: follow_leader/grid.velocity_rmse_mps, weight: 2 }
  - { metric: grid.dynamic_tpr, weight: -1 }
constraints:
  - { metric: crossing_135/grid.dynamic_fpr, max: 0.05 }
)",
                           "space.yaml");
  spec.budget = 5;
  spec.out = out_dir("judge");
  const Tuning tuning = make_tuning(spec);
  Trial trial;
  trial.number = 1;
  using Runs = std::map<std::string, std::vector<std::map<std::string, double>>>;
  Runs runs = {{"follow_leader",
                {{{"grid.velocity_rmse_mps", 1.0}, {"grid.dynamic_tpr", 0.9}},
                 {{"grid.velocity_rmse_mps", 3.0}, {"grid.dynamic_tpr", 0.7}},
                 {{"grid.velocity_rmse_mps", 1.5}, {"grid.dynamic_tpr", 0.8}}}},
               {"crossing_135",
                {{{"grid.dynamic_fpr", 0.01}, {"grid.dynamic_tpr", 0.6}},
                 {{"grid.dynamic_fpr", 0.02}, {"grid.dynamic_tpr", 0.6}},
                 {{"grid.dynamic_fpr", 0.2}, {"grid.dynamic_tpr", 0.6}}}}};
  TrialResult r = judge_trial(tuning, trial, runs, {});
  EXPECT_TRUE(r.feasible) << r.reason;
  EXPECT_DOUBLE_EQ(r.terms[0], 1.5);                 // the median of 1, 3, 1.5
  EXPECT_DOUBLE_EQ(r.terms[1], (0.8 + 0.6) / 2);     // a bare metric: the mean of the scenarios' medians
  EXPECT_DOUBLE_EQ(r.total, 2 * 1.5 - 0.7);
  EXPECT_DOUBLE_EQ(r.constraints[0], 0.02);
  ASSERT_EQ(r.fitness.size(), 1u);
  EXPECT_DOUBLE_EQ(r.fitness[0], r.total);

  runs["crossing_135"][0]["grid.dynamic_fpr"] = 0.1;  // median 0.1 > 0.05
  r = judge_trial(tuning, trial, runs, {});
  EXPECT_FALSE(r.feasible);
  EXPECT_NE(r.reason.find("constraint broken: crossing_135/grid.dynamic_fpr = 0.1 > 0.05"), std::string::npos) << r.reason;
  EXPECT_GT(r.fitness[0], 1e5);

  runs["crossing_135"][0]["grid.dynamic_fpr"] = 0.01;
  runs["follow_leader"][1].erase("grid.velocity_rmse_mps");  // absent in one seed
  r = judge_trial(tuning, trial, runs, {});
  EXPECT_FALSE(r.feasible);
  EXPECT_TRUE(std::isnan(r.terms[0]));
  EXPECT_NE(r.reason.find("missing metric follow_leader/grid.velocity_rmse_mps"), std::string::npos) << r.reason;

  runs["follow_leader"][1]["grid.velocity_rmse_mps"] = std::nan("");  // NaN counts as missing too
  EXPECT_FALSE(judge_trial(tuning, trial, runs, {}).feasible);
  runs["follow_leader"][1]["grid.velocity_rmse_mps"] = 3.0;
  r = judge_trial(tuning, trial, runs, {"crossing_135 seed 2: pgt run exited 2 (see run.log)"});
  EXPECT_FALSE(r.feasible);
  EXPECT_NE(r.reason.find("pgt run exited 2"), std::string::npos);
}

TEST(Tune, ParetoFrontAndBest) {
  auto result = [](int number, double total, double second, bool feasible) {
    TrialResult r;
    r.trial.number = number;
    r.total = total;
    r.second = second;
    r.feasible = feasible;
    return r;
  };
  const std::vector<TrialResult> results = {result(0, 1.0, 1.0, true),  result(1, 2.0, 0.5, true),
                                            result(2, 2.5, 0.6, true),  result(3, 0.5, 3.0, true),
                                            result(4, 0.1, 0.1, false), result(5, 3.0, 0.2, true)};
  std::vector<int> front;
  for (const TrialResult* r : pareto_front(results)) front.push_back(r->trial.number);
  EXPECT_EQ(front, (std::vector<int>{3, 0, 1, 5}));  // 2 is dominated by 1; 4 is infeasible
  ASSERT_NE(best_trial(results), nullptr);
  EXPECT_EQ(best_trial(results)->trial.number, 3);  // the baseline (0) is not a candidate
}

}  // namespace
}  // namespace pgt::eval

namespace pgt::eval {
namespace {

// A tuning's id (its folder's identity, tune.json) covers contents, not paths, as a sweep's: the
// same scenario moved is the same tuning; an edited scenario.yaml is another, which the old folder
// refuses naming what may differ.
TEST(Tune, TheIdFollowsContentsNotPaths) {
  const fs::path root = out_dir("id_contents");
  const fs::path scn = root / "here" / "follow_leader";
  fs::create_directories(scn);
  for (const auto& e : fs::directory_iterator(kScenarios / "follow_leader"))
    if (e.is_regular_file()) fs::copy_file(e.path(), scn / e.path().filename());
  TuneSpec spec;
  spec.scenarios = {scn};
  spec.space = parse_space(kTwoParameterSpace, root / "space.yaml");
  spec.frames = 3;
  spec.budget = 6;
  spec.population = 6;
  spec.out = root / "tune";
  const Tuning tuning = make_tuning(spec);
  claim_tune_folder(tuning);
  fs::rename(root / "here", root / "there");
  TuneSpec moved = spec;
  moved.scenarios = {root / "there" / "follow_leader"};
  const Tuning moved_tuning = make_tuning(moved);
  EXPECT_EQ(moved_tuning.id, tuning.id);
  EXPECT_NO_THROW(claim_tune_folder(moved_tuning));
  const fs::path yaml = root / "there" / "follow_leader" / "scenario.yaml";
  const std::string text = testing::read_text(yaml);
  std::ofstream(yaml) << std::string(text).replace(text.find("sensor: stereo"), 14, "sensor: ideal");
  const Tuning edited = make_tuning(moved);
  EXPECT_NE(edited.id, tuning.id);
  try {
    claim_tune_folder(edited);
    ADD_FAILURE() << "the old folder took the edited tuning";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("holds tuning " + tuning.id + ", not this one (" + edited.id +
                                         "): other scenarios or scenario contents"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace pgt::eval
