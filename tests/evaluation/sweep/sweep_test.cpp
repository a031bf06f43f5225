// pgt sweep: the plan, resuming, failed points and the merged table. Points run as children of
// the real pgt binary (PGT_BINARY_DIR/pgt), 10 frames each.
#include <algorithm>

#include <gtest/gtest.h>

#include <sys/stat.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <cstdlib>
#include <regex>
#include <sstream>

#include <sys/wait.h>

#include "evaluation/cli/commands.h"
#include "tests/evaluation/test_files.h"
#include "evaluation/scenario/scenario.h"
#include "evaluation/sweep/sweep.h"
#include "tracker/grid/tracker_config.h"
#include "tracker/stereo/stereo_config.h"

namespace pgt::eval {
namespace {

namespace fs = std::filesystem;
const fs::path kScenarios = fs::path(PGT_SOURCE_DIR) / "scenarios";
const fs::path kPgt = fs::path(PGT_BINARY_DIR) / "pgt";

fs::path out_dir(const std::string& name) { return testing::scratch_dir("sweep", name); }
std::string read(const fs::path& p) { return testing::read_text(p); }

// The value in `column` (by its header name) of CSV line `row`; the fields here have no quotes.
double cell(const std::vector<std::string>& rows, std::size_t row, const std::string& column) {
  auto fields = [](const std::string& line) {
    std::vector<std::string> out;
    std::istringstream in(line);
    for (std::string f; std::getline(in, f, ',');) out.push_back(f);
    return out;
  };
  const auto header = fields(rows.at(0)), values = fields(rows.at(row));
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == column) return i < values.size() && !values[i].empty() ? std::stod(values[i]) : NAN;
  ADD_FAILURE() << "no column " << column;
  return NAN;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

SweepSpec small_spec(const fs::path& out) {
  SweepSpec spec;
  spec.scenarios = {kScenarios / "follow_leader"};
  spec.parameters = {{"tracker.particles_per_cell", {"10", "25"}}};
  spec.seeds = {1, 2};
  spec.frames = 10;
  spec.out = out;
  return spec;
}

fs::path fake_pgt(const std::string& name, const std::string& body) {
  const fs::path file = out_dir("bin_" + name);
  fs::create_directories(file.parent_path());
  std::ofstream(file) << "#!/bin/sh\n" << body << "\n";
  fs::permissions(file, fs::perms::owner_all);
  return file;
}

TEST(SweepParse, ParametersAndSeeds) {
  const SweepParameter p = parse_sweep_parameter("tracker.particles_per_cell=10,25,50");
  EXPECT_EQ(p.key, "tracker.particles_per_cell");
  EXPECT_EQ(p.values, (std::vector<std::string>{"10", "25", "50"}));
  EXPECT_THROW(parse_sweep_parameter("tracker.particles_per_cell="), ScenarioError);
  EXPECT_THROW(parse_sweep_parameter("tracker.particles_per_cell=10,,25"), ScenarioError);
  EXPECT_THROW(parse_sweep_parameter("tracker.particles_per_cell=10,10"), ScenarioError);
  EXPECT_THROW(parse_sweep_parameter("=10"), ScenarioError);
  EXPECT_EQ(parse_seeds("1-3,7"), (std::vector<std::uint64_t>{1, 2, 3, 7}));
  EXPECT_EQ(parse_seeds("4"), (std::vector<std::uint64_t>{4}));
  EXPECT_THROW(parse_seeds("3-1"), ScenarioError);
  EXPECT_THROW(parse_seeds("1-3,2"), ScenarioError);
  EXPECT_THROW(parse_seeds("a"), ScenarioError);
  EXPECT_THROW(parse_seeds(""), ScenarioError);
}

TEST(SweepPlan, ProductOrderAndStableId) {
  SweepSpec spec = small_spec(out_dir("plan"));
  spec.parameters.push_back({"tracker.model", {"seed", "journal"}});
  const SweepPlan plan = make_plan(spec);
  ASSERT_EQ(plan.points.size(), 8u);  // 2 N_C x 2 models x 2 seeds
  EXPECT_EQ(plan.points[0].params, (std::vector<std::pair<std::string, std::string>>{
                                       {"tracker.particles_per_cell", "10"}, {"tracker.model", "seed"}}));
  EXPECT_EQ(plan.points[1].seed, 2u);
  EXPECT_EQ(plan.points[2].params[1].second, "journal");
  EXPECT_EQ(plan.points[7].params[0].second, "25");
  EXPECT_EQ(plan.points[7].scenario_name, "follow_leader");
  EXPECT_EQ(make_plan(spec).id, plan.id);
  spec.seeds = {1, 3};
  EXPECT_NE(make_plan(spec).id, plan.id);

  // The plan file reads back to the same plan; an edited one is refused.
  const fs::path file = out_dir("plan.json");
  fs::create_directories(file.parent_path());
  std::ofstream(file) << plan_json(plan);
  EXPECT_EQ(read_plan(file).id, plan.id);
  EXPECT_EQ(read_plan(file).points.size(), 8u);
  std::string text = read(file);
  text.replace(text.find("\"25\""), 4, "\"26\"");
  std::ofstream(file) << text;
  EXPECT_THROW(read_plan(file), ScenarioError);
}

// Numbers a damaged or hostile plan may hold where whole numbers belong: each is refused by name,
// with no cast (the cast of a float beyond int's range is undefined: fuzz_sweep_plan, under UBSan,
// found "pgt_sweep_plan": 1.9e37 and "seeds": [8.9e111]).
TEST(SweepPlan, RefusesNumbersThatAreNotWholeOrDoNotFit) {
  SweepSpec spec = small_spec(out_dir("plan_numbers"));
  const std::string good = plan_json(make_plan(spec));
  const fs::path file = out_dir("plan_numbers.json");
  fs::create_directories(file.parent_path());
  auto refused = [&](const std::string& from, const std::string& to) {
    std::string text = good;
    const auto at = text.find(from);
    if (at == std::string::npos) return ::testing::AssertionFailure() << "no " << from << " in the plan";
    text.replace(at, from.size(), to);
    std::ofstream(file) << text;
    try {
      read_plan(file);
    } catch (const ScenarioError& e) {
      return std::string(e.what()).find(file.string()) == 0 ? ::testing::AssertionSuccess()
                                                           : ::testing::AssertionFailure() << e.what();
    }
    return ::testing::AssertionFailure() << to << " was taken";
  };
  EXPECT_TRUE(refused("\"pgt_sweep_plan\": 1", "\"pgt_sweep_plan\": 1.88889e37"));
  EXPECT_TRUE(refused("\"pgt_sweep_plan\": 1", "\"pgt_sweep_plan\": 1.0"));
  EXPECT_TRUE(refused("\"seeds\": [\n    1", "\"seeds\": [\n    8.9e111"));
  EXPECT_TRUE(refused("\"frames\": 10", "\"frames\": 3000000000"));
  EXPECT_TRUE(refused("\"frames\": 10", "\"frames\": 1e300"));
}

TEST(SweepCommand, BadInputIsOneLineAndExitTwo) {
  const std::string scenario = (kScenarios / "follow_leader").string();
  const fs::path out = out_dir("bad");
  EXPECT_EQ(pgt_main({"sweep", scenario, "--param", "tracker.particles_per_cel=10,25", "--out", out.string()}), 2);
  EXPECT_EQ(pgt_main({"sweep", scenario, "--param", "stereo.nonsense=1", "--out", out.string()}), 2);
  EXPECT_EQ(pgt_main({"sweep", scenario, "--param", "tracker.particles_per_cell=", "--out", out.string()}), 2);
  EXPECT_EQ(pgt_main({"sweep", scenario, "--param", "tracker.particles_per_cell=10,0", "--out", out.string()}), 2);
  EXPECT_EQ(pgt_main({"sweep", scenario, "--param", "tracker.model=seed,paper", "--out", out.string()}), 2);
  EXPECT_EQ(pgt_main({"sweep", scenario, "--param", "tracker.particles_per_cell=10", "--seeds", "5-1", "--out", out.string()}), 2);
  EXPECT_EQ(pgt_main({"sweep", scenario, "--param", "tracker.particles_per_cell=10"}), 2);  // no --out
  EXPECT_EQ(pgt_main({"sweep", (kScenarios / "nowhere").string(), "--param", "tracker.particles_per_cell=10", "--out",
                           out.string()}),
            2);
  EXPECT_FALSE(fs::exists(out)) << "nothing may be written before the sweep is valid";

  // A plan, then its points out of range, and a plan used against another sweep's folder.
  const fs::path plan_a = out_dir("plan_a.json"), plan_b = out_dir("plan_b.json");
  ASSERT_EQ(pgt_main({"sweep", scenario, "--param", "tracker.particles_per_cell=10,25", "--frames", "5", "--out",
                           out.string(), "--plan", plan_a.string()}),
            0);
  EXPECT_TRUE(fs::exists(out / "sweep.json"));
  EXPECT_EQ(pgt_main({"sweep", "--plan", plan_a.string(), "--count"}), 0);
  EXPECT_EQ(pgt_main({"sweep", "--plan", plan_a.string(), "--point", "2"}), 2);
  EXPECT_EQ(pgt_main({"sweep", "--plan", plan_a.string(), "--point", "-1"}), 2);
  EXPECT_EQ(pgt_main({"sweep", scenario, "--param", "tracker.particles_per_cell=50", "--out", out_dir("other").string(),
                           "--plan", plan_b.string()}),
            0);
  EXPECT_EQ(pgt_main({"sweep", "--plan", plan_b.string(), "--point", "0", "--out", out.string()}), 2);
  EXPECT_EQ(pgt_main({"sweep", scenario, "--param", "tracker.particles_per_cell=50", "--out", out.string()}), 2);
  EXPECT_FALSE(fs::exists(out / "points" / "0"));
  EXPECT_EQ(pgt_main({"sweep", "--plan", (out / "missing.json").string(), "--point", "0"}), 2);
  EXPECT_EQ(pgt_main({"sweep", "--merge", out_dir("not_a_sweep").string()}), 2);
}

TEST(SweepRun, RunsMergesAndResumes) {
  ASSERT_TRUE(fs::exists(kPgt)) << kPgt;
  const fs::path out = out_dir("local");
  const SweepPlan plan = make_plan(small_spec(out));
  claim_sweep_folder(plan);
  SweepRunOptions options;
  options.exe = kPgt;
  options.jobs = 2;
  int events = 0;
  options.on_event = [&](const PointEvent& e) { events += e.kind == PointEvent::Kind::finished; };
  const SweepRunSummary first = run_sweep(plan, options);
  EXPECT_EQ(first.ran, 4);
  EXPECT_EQ(first.failed, 0);
  EXPECT_EQ(events, 4);
  for (const auto& p : plan.points) EXPECT_TRUE(point_finished(plan, p)) << p.index;

  MergeSummary merged = merge_sweep(out);
  EXPECT_EQ(merged.finished, 4);
  EXPECT_TRUE(merged.unfinished.empty());
  auto rows = lines(read(out / "sweep.csv"));
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_EQ(rows[0].rfind("point,scenario,tracker.particles_per_cell,seed,checks_passed,checks_total,", 0), 0u)
      << rows[0];
  for (const char* column : {"objects.leader.speed_mae_kmh", "objects.leader.speed_lag_frames", "grid.dynamic_tpr",
                             "timing_ms.tracking", "timing_ms.total", "particles.mean"})
    EXPECT_NE(rows[0].find(column), std::string::npos) << column;
  EXPECT_EQ(rows[1].rfind("0,follow_leader,10,1,", 0), 0u) << rows[1];
  EXPECT_EQ(rows[2].rfind("1,follow_leader,10,2,", 0), 0u) << rows[2];
  EXPECT_EQ(rows[4].rfind("3,follow_leader,25,2,", 0), 0u) << rows[4];
  // N_C really reached the tracker: 25 particles per cell give more particles than 10.
  EXPECT_GT(cell(rows, 3, "particles.mean"), 1.5 * cell(rows, 1, "particles.mean"));
  EXPECT_GT(cell(rows, 1, "timing_ms.tracking"), 0);
  const std::string report = read(out / "report.html");
  EXPECT_NE(report.find("data:image/png;base64,"), std::string::npos);
  EXPECT_NE(report.find("tracker.model=seed,journal"), std::string::npos);  // the model table's note
  EXPECT_TRUE(fs::exists(out / "plots" / "tradeoff_follow_leader_objects_leader_speed_mae_kmh.png"));
  // sweep.md: a column per value of the swept parameter, a row per metric, medians over the seeds.
  EXPECT_EQ(merged.markdown, out / "sweep.md");
  const auto md = lines(read(out / "sweep.md"));
  const auto header = std::find(md.begin(), md.end(), "| metric | 10 | 25 |");
  ASSERT_NE(header, md.end()) << read(out / "sweep.md");
  const std::string lag = "| `objects.leader.speed_lag_frames` |";
  EXPECT_TRUE(std::any_of(md.begin(), md.end(), [&](const std::string& l) { return l.rfind(lag, 0) == 0; }));

  // Resume: point 1 "died" before its point.json, point 2's point.json names other parameters,
  // point 3 has a half-written metrics.json. Only those three run again.
  const auto untouched = fs::last_write_time(point_dir(plan, 0) / "metrics.json");
  fs::remove(point_dir(plan, 1) / "point.json");
  {
    std::string text = read(point_dir(plan, 2) / "point.json");
    const auto key = text.find("\"key\": \"") + 8;
    text[key] = text[key] == '0' ? '1' : '0';
    std::ofstream(point_dir(plan, 2) / "point.json") << text;
  }
  std::ofstream(point_dir(plan, 3) / "metrics.json") << "{\n  \"scenario\": \"follow_leader\",\n  \"fra";
  EXPECT_FALSE(point_finished(plan, plan.points[1]));
  EXPECT_FALSE(point_finished(plan, plan.points[2]));
  EXPECT_FALSE(point_finished(plan, plan.points[3]));
  merged = merge_sweep(out);
  EXPECT_EQ(merged.unfinished, (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(lines(read(out / "sweep.csv")).size(), 2u);
  const SweepRunSummary second = run_sweep(plan, options);
  EXPECT_EQ(second.ran, 3);
  EXPECT_EQ(second.skipped, 1);
  EXPECT_EQ(fs::last_write_time(point_dir(plan, 0) / "metrics.json"), untouched);
  EXPECT_EQ(run_sweep(plan, options).skipped, 4);
  EXPECT_EQ(merge_sweep(out).finished, 4);
}

// A resume trusts contents, not names: a point finished before scenario.yaml, a route file or a
// file it includes changed is not finished (issue 26: a sweep reported "4 already finished" with
// the old numbers after sensor: stereo became ideal); the same bytes again make it finished again.
TEST(SweepRun, APointDoneOnOtherContentsIsNotFinished) {
  ASSERT_TRUE(fs::exists(kPgt)) << kPgt;
  const fs::path out = out_dir("contents");
  const fs::path scn = out_dir("contents_scenario") / "follow_leader";
  fs::create_directories(scn);
  for (const auto& e : fs::directory_iterator(kScenarios / "follow_leader"))
    if (e.is_regular_file()) fs::copy_file(e.path(), scn / e.path().filename());
  // The routes through an include, as SUMO reads them.
  const std::string routes = read(scn / "follow_leader.rou.xml");
  std::ofstream(scn / "follow_leader.rou.xml") << "<routes>\n  <include href=\"vehicles.xml\"/>\n</routes>\n";
  std::string vehicles = routes.substr(routes.find("<routes>") + 8);
  vehicles = vehicles.substr(0, vehicles.find("</routes>"));
  std::ofstream(scn / "vehicles.xml") << "<routes>" << vehicles << "</routes>\n";
  SweepSpec spec;
  spec.scenarios = {scn};
  spec.parameters = {{"tracker.particles_per_cell", {"10"}}};
  spec.frames = 3;
  spec.out = out;
  const SweepPlan plan = make_plan(spec);
  claim_sweep_folder(plan);
  SweepRunOptions options;
  options.exe = kPgt;
  ASSERT_EQ(run_sweep(plan, options).ran, 1);
  ASSERT_TRUE(point_finished(make_plan(spec), plan.points[0]));
  const std::string yaml = read(scn / "scenario.yaml");
  const auto sensor = yaml.find("sensor: stereo");
  ASSERT_NE(sensor, std::string::npos);
  std::ofstream(scn / "scenario.yaml") << std::string(yaml).replace(sensor, 14, "sensor: ideal");
  EXPECT_FALSE(point_finished(make_plan(spec), plan.points[0])) << "scenario.yaml changed";
  std::ofstream(scn / "scenario.yaml") << yaml;
  EXPECT_TRUE(point_finished(make_plan(spec), plan.points[0])) << "the same bytes again";
  std::ofstream(scn / "vehicles.xml", std::ios::app) << "<!-- edited -->\n";
  EXPECT_FALSE(point_finished(make_plan(spec), plan.points[0])) << "an included route file changed";
  EXPECT_EQ(run_sweep(make_plan(spec), options).ran, 1);
}

TEST(SweepRun, FailedAndKilledPointsAreRecordedAndRerun) {
  ASSERT_TRUE(fs::exists(kPgt)) << kPgt;
  const fs::path out = out_dir("failing");
  SweepSpec spec = small_spec(out);
  spec.seeds = {1};
  const SweepPlan plan = make_plan(spec);
  claim_sweep_folder(plan);
  SweepRunOptions options;
  std::vector<int> codes;
  options.on_event = [&](const PointEvent& e) {
    if (e.kind == PointEvent::Kind::failed) codes.push_back(e.exit_code);
  };

  // A run that exits 2 (a fault), and one killed by a signal after writing metrics.json.
  options.exe = fake_pgt("exit2", "echo broken >&2; exit 2");
  EXPECT_EQ(run_sweep(plan, options).failed, 2);
  options.exe = fake_pgt("killed", "out=$5; mkdir -p \"$out\"; echo '{}' > \"$out/metrics.json\"; kill -KILL $$");
  EXPECT_EQ(run_sweep(plan, options, {1}).failed, 1);
  EXPECT_EQ(codes, (std::vector<int>{2, 2, 128 + 9}));
  EXPECT_TRUE(fs::exists(point_dir(plan, 0) / "failed.json"));
  EXPECT_FALSE(fs::exists(point_dir(plan, 1) / "point.json"));
  EXPECT_NE(read(point_dir(plan, 0) / "run.log").find("broken"), std::string::npos);
  const MergeSummary partial = merge_sweep(out);
  EXPECT_EQ(partial.finished, 0);
  EXPECT_EQ(partial.unfinished, (std::vector<int>{0, 1}));
  EXPECT_EQ(pgt_main({"sweep", "--merge", out.string()}), 2);

  // The real binary reruns both; exit 1 (a check failed) is a finished point.
  options.exe = kPgt;
  const SweepRunSummary rerun = run_sweep(plan, options);
  EXPECT_EQ(rerun.ran, 2);
  EXPECT_FALSE(fs::exists(point_dir(plan, 0) / "failed.json"));
  for (const auto& p : plan.points) {
    ASSERT_TRUE(point_exit_code(plan, p).has_value());
    EXPECT_LE(*point_exit_code(plan, p), 1);
  }
  const int merge_code = pgt_main({"sweep", "--merge", out.string()});
  EXPECT_TRUE(merge_code == 0 || merge_code == 1) << merge_code;
}

TEST(SweepRun, ModelTableWhenTheModelIsSwept) {
  ASSERT_TRUE(fs::exists(kPgt)) << kPgt;
  const fs::path out = out_dir("models");
  SweepSpec spec = small_spec(out);
  spec.parameters = {{"tracker.model", {"seed", "journal"}}};
  spec.seeds = {1};
  const SweepPlan plan = make_plan(spec);
  claim_sweep_folder(plan);
  SweepRunOptions options;
  options.exe = kPgt;
  options.jobs = 2;
  ASSERT_EQ(run_sweep(plan, options).ran, 2);
  merge_sweep(out);
  const std::string report = read(out / "report.html");
  EXPECT_EQ(report.find("tracker.model=seed,journal"), std::string::npos);
  EXPECT_NE(report.find("<th>seed</th><th>journal</th>"), std::string::npos);
  EXPECT_NE(report.find("objects.leader.speed_mae_kmh"), std::string::npos);
  // The journal model keeps more particles alive than the seed model (particle age, distance cue).
  const auto rows = lines(read(out / "sweep.csv"));
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[1].rfind("0,follow_leader,seed,1,", 0), 0u);
  EXPECT_EQ(rows[2].rfind("1,follow_leader,journal,1,", 0), 0u);
  EXPECT_GT(cell(rows, 2, "particles.mean"), cell(rows, 1, "particles.mean"));
}

}  // namespace
}  // namespace pgt::eval

namespace pgt::eval {
namespace {

// A copy of follow_leader at `dir`/follow_leader (its name: stays follow_leader).
fs::path copy_follow_leader(const fs::path& dir) {
  const fs::path scn = dir / "follow_leader";
  fs::create_directories(scn);
  for (const auto& e : fs::directory_iterator(kScenarios / "follow_leader"))
    if (e.is_regular_file()) fs::copy_file(e.path(), scn / e.path().filename());
  return scn;
}

// The sweep id is its folder's identity (sweep.json) and covers contents, not paths: the same
// scenario moved to another folder (given by another path) is the same sweep and its finished points
// count; an edited scenario.yaml makes another sweep, whose plan the old folder refuses (exit 2 on
// the command line), so no old result is reused; a folder renamed without name: is another
// scenario name and so another sweep.
TEST(SweepPlan, TheIdFollowsContentsNotPaths) {
  ASSERT_TRUE(fs::exists(kPgt)) << kPgt;
  const fs::path root = out_dir("id_contents");
  const fs::path here = copy_follow_leader(root / "here");
  SweepSpec spec;
  spec.scenarios = {here};
  spec.parameters = {{"tracker.particles_per_cell", {"10"}}};
  spec.frames = 3;
  spec.out = root / "sweep";
  const SweepPlan plan = make_plan(spec);
  claim_sweep_folder(plan);
  SweepRunOptions options;
  options.exe = kPgt;
  ASSERT_EQ(run_sweep(plan, options).ran, 1);

  // Moved: the same id, the point finished; claiming the folder again is a resume.
  fs::rename(root / "here", root / "there");
  SweepSpec moved = spec;
  moved.scenarios = {root / "there" / "follow_leader"};
  const SweepPlan moved_plan = make_plan(moved);
  EXPECT_EQ(moved_plan.id, plan.id);
  EXPECT_NO_THROW(claim_sweep_folder(moved_plan));
  EXPECT_TRUE(point_finished(moved_plan, moved_plan.points[0]));
  EXPECT_EQ(run_sweep(moved_plan, options).ran, 0);

  // Edited: another sweep; the folder holding the old one refuses it, naming what differs.
  const fs::path yaml = root / "there" / "follow_leader" / "scenario.yaml";
  const std::string text = read(yaml);
  std::ofstream(yaml) << std::string(text).replace(text.find("sensor: stereo"), 14, "sensor: ideal");
  const SweepPlan edited = make_plan(moved);
  EXPECT_NE(edited.id, plan.id);
  try {
    claim_sweep_folder(edited);
    ADD_FAILURE() << "the old folder took the edited sweep";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("holds sweep " + plan.id + ", not this plan's " + edited.id +
                                         ": other scenarios or scenario contents"),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(point_finished(edited, edited.points[0]));
  // The same bytes again: the same sweep.
  std::ofstream(yaml) << text;
  EXPECT_EQ(make_plan(moved).id, plan.id);

  // Renamed without a name: key, the folder's name is the scenario's: another sweep.
  std::ofstream(yaml) << std::regex_replace(text, std::regex("\nname: follow_leader\n"), "\n");
  const SweepPlan unnamed = make_plan(moved);
  fs::rename(root / "there" / "follow_leader", root / "there" / "leader2");
  moved.scenarios = {root / "there" / "leader2"};
  const SweepPlan renamed = make_plan(moved);
  EXPECT_EQ(renamed.points[0].scenario_name, "leader2");
  EXPECT_NE(renamed.id, unnamed.id);

  // On the command line: the edited scenario into the old folder is exit 2, one line.
  std::ofstream(root / "there" / "leader2" / "scenario.yaml") << std::string(text).replace(text.find("sensor: stereo"), 14, "sensor: ideal");
  const std::string command = "'" + kPgt.string() + "' sweep '" + (root / "there" / "leader2").string() +
                              "' --param tracker.particles_per_cell=10 --frames 3 --out '" + (root / "sweep").string() +
                              "' >'" + (root / "cli.log").string() + "' 2>&1";
  const int status = std::system(command.c_str());
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 2) << read(root / "cli.log");
  EXPECT_NE(read(root / "cli.log").find("holds sweep " + plan.id), std::string::npos) << read(root / "cli.log");
}

}  // namespace
}  // namespace pgt::eval

namespace pgt::eval {
namespace {

// The point count is bounded at each product: 64 parameters of two values each (2^64 points)
// wrapped to 0 points, a sweep of nothing, before.
TEST(SweepPlan, APointCountBeyondSixtyFourBitsIsRefused) {
  SweepSpec spec;
  spec.scenarios = {kScenarios / "follow_leader"};
  spec.out = out_dir("overflow");
  std::vector<std::pair<std::string, std::string>> keys = grid::tracker_parameters().values(grid::TrackerConfig{});
  for (auto& kv : stereo::stereo_parameters().values(stereo::StereoConfig{})) keys.push_back(kv);
  for (const auto& [key, value] : keys) {
    if (spec.parameters.size() == 64) break;
    if (key == "tracker.seed" || key.find("ransac_seed") != std::string::npos) continue;  // set from the run's seed
    spec.parameters.push_back({key, {value, value}});
  }
  ASSERT_EQ(spec.parameters.size(), 64u);
  try {
    const SweepPlan plan = make_plan(spec);
    ADD_FAILURE() << "a plan of " << plan.points.size() << " points";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("more than a million points"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pgt::eval
