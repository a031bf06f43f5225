// Verdict rules of one metric, matching two outputs, and reading suite and sweep folders.
#include "evaluation/compare/compare.h"

#include <gtest/gtest.h>

#include "tests/evaluation/compare/synthetic_outputs.h"
#include "tests/evaluation/test_files.h"

namespace pgt::eval {
namespace {

namespace fs = std::filesystem;

MetricComparison row(const std::vector<double>& base, const std::vector<double>& now, const std::string& metric) {
  return compare_metric(base, now, direction_of(metric));
}

TEST(CompareMetric, LowerIsBetter) {
  const std::string m = "objects.leader.speed_mae_kmh";
  const auto better = row({1.63, 1.58, 1.65}, {1.21, 1.25, 1.19}, m);
  EXPECT_EQ(better.verdict, Verdict::improved);
  EXPECT_TRUE(better.significant);
  EXPECT_LT(*better.ci_high, 0);
  const auto worse = row({1.63, 1.58, 1.65}, {1.71, 1.75, 1.69, 1.80}, m);
  EXPECT_EQ(worse.verdict, Verdict::regressed);
  EXPECT_NEAR(worse.difference, 0.1175, 1e-12);
  EXPECT_NEAR(*worse.p, 0.0144453652653086, 1e-11);  // welch_test.cpp's independently computed value
  EXPECT_EQ(worse.n_base, 3);
  EXPECT_EQ(worse.n_new, 4);
  const auto noise = row({1.63, 1.58, 1.65}, {1.60, 1.66, 1.57}, m);
  EXPECT_EQ(noise.verdict, Verdict::unchanged);
  EXPECT_FALSE(noise.significant);
  EXPECT_LT(*noise.ci_low, 0);
  EXPECT_GT(*noise.ci_high, 0);
}

TEST(CompareMetric, HigherIsBetter) {
  EXPECT_EQ(row({0.80, 0.82, 0.81}, {0.90, 0.91, 0.92}, "grid.dynamic_tpr").verdict, Verdict::improved);
  EXPECT_EQ(row({0.80, 0.82, 0.81}, {0.70, 0.71, 0.72}, "grid.dynamic_tpr").verdict, Verdict::regressed);
}

TEST(CompareMetric, NoDirectionReportsTheDifferenceOnly) {
  for (const char* m : {"objects.leader.frames_visible", "a.metric_nobody_declared"}) {
    const auto r = row({100, 101, 102}, {200, 201, 202}, m);
    EXPECT_EQ(r.verdict, Verdict::not_applicable) << m;
    EXPECT_NEAR(r.difference, 100, 1e-12);
    EXPECT_TRUE(r.ci_low && r.ci_high);
    EXPECT_TRUE(r.significant);  // the test is still reported
  }
  EXPECT_FALSE(row({1, 2}, {1, 2}, "a.metric_nobody_declared").direction);
}

TEST(CompareMetric, ConstantSamples) {
  const std::string m = "objects.leader.speed_lag_frames";
  const auto same = row({6, 6, 6}, {6, 6, 6}, m);
  EXPECT_EQ(same.verdict, Verdict::unchanged);
  EXPECT_EQ(same.difference, 0.0);
  EXPECT_EQ(*same.ci_low, 0.0);
  EXPECT_EQ(*same.ci_high, 0.0);
  // std 0 on both sides and a different value: a certain change.
  const auto moved = row({6, 6, 6}, {110, 110, 110}, m);
  EXPECT_EQ(moved.verdict, Verdict::regressed);
  EXPECT_EQ(*moved.p, 0.0);
  EXPECT_EQ(*moved.ci_low, 104.0);
  EXPECT_EQ(*moved.ci_high, 104.0);
  EXPECT_EQ(row({110, 110}, {6, 6, 6}, m).verdict, Verdict::improved);
}

TEST(CompareMetric, OneRunASide) {
  const std::string m = "grid.dynamic_fpr";
  const auto same = row({0.09}, {0.09}, m);
  EXPECT_EQ(same.verdict, Verdict::unchanged);
  EXPECT_FALSE(same.ci_low);
  EXPECT_FALSE(same.p);
  const auto moved = row({0.09}, {0.5}, m);
  EXPECT_EQ(moved.verdict, Verdict::changed);  // worse, but one run cannot tell noise from change
  EXPECT_FALSE(moved.significant);
  EXPECT_NEAR(moved.difference, 0.41, 1e-12);
  EXPECT_EQ(row({0.09}, {0.5, 0.5, 0.5}, m).verdict, Verdict::changed);
  EXPECT_EQ(row({0.5, 0.5}, {0.5}, m).verdict, Verdict::unchanged);
  EXPECT_EQ(row({0.4, 0.6}, {0.5}, m).verdict, Verdict::changed);  // same mean, different values
  EXPECT_EQ(row({1}, {2}, "particles.mean").verdict, Verdict::not_applicable);
}

TEST(CompareMetric, NeesIsJudgedByItsDistanceFromTwo) {
  const std::string m = "grid.nees_mean";
  // 3.1 -> 2.1: the raw difference is negative, and it moved towards 2.
  const auto toward = row({3.1, 2.9, 3.3}, {2.1, 2.0, 2.2}, m);
  EXPECT_EQ(toward.verdict, Verdict::improved);
  EXPECT_NEAR(toward.difference, -1.0, 1e-12);
  EXPECT_NEAR(*toward.p, 0.00479799969912804, 1e-11);  // the raw values' test (mpmath)
  ASSERT_TRUE(toward.p_target);
  EXPECT_LT(*toward.p_target, 0.05);
  // 1.0 -> 2.0 is a positive difference and also an improvement; 2.0 -> 3.5 a regression.
  EXPECT_EQ(row({1.0, 1.1, 0.9}, {2.0, 1.9, 2.1}, m).verdict, Verdict::improved);
  EXPECT_EQ(row({2.0, 1.9, 2.1}, {3.5, 3.4, 3.6}, m).verdict, Verdict::regressed);
  // 1.5 -> 2.5: as far from 2 as before, though the raw values differ significantly.
  const auto across = row({1.5, 1.4, 1.6}, {2.5, 2.4, 2.6}, m);
  EXPECT_EQ(across.verdict, Verdict::unchanged);
  EXPECT_TRUE(*across.p < 0.05);
}

ScenarioSamples samples(const std::string& key, std::map<std::string, std::vector<double>> metrics,
                        std::set<std::string> checked = {}) {
  ScenarioSamples s;
  s.key = s.name = key;
  s.metrics = std::move(metrics);
  s.checked = std::move(checked);
  return s;
}

TEST(CompareOutputs, RowsOnlyForMetricsBothHave) {
  OutputSamples base, now;
  base.scenarios = {samples("a", {{"grid.dynamic_fpr", {0.1, 0.1}}, {"grid.nees_mean", {2, 2}}, {"x.gone", {1}}},
                            {"grid.dynamic_fpr"}),
                    samples("b", {{"timing_ms.total", {40, 41, 39}}})};
  now.scenarios = {samples("a", {{"grid.dynamic_fpr", {0.3, 0.3}}, {"grid.nees_mean", {}}, {"x.new", {1}}}),
                   samples("b", {{"timing_ms.total", {80, 81, 79}}}, {"timing_ms.total"})};
  const Comparison c = compare_outputs(base, now);
  ASSERT_EQ(c.rows.size(), 2u);
  EXPECT_EQ(c.rows[0].scenario, "a");
  EXPECT_EQ(c.rows[0].metric, "grid.dynamic_fpr");
  EXPECT_TRUE(c.rows[0].checked);  // named by BASE's check
  EXPECT_EQ(c.rows[0].verdict, Verdict::regressed);
  EXPECT_TRUE(c.rows[1].checked);  // named by NEW's check: a checked timing counts
  EXPECT_EQ(c.rows[1].verdict, Verdict::regressed);
  ASSERT_EQ(c.scenarios.size(), 2u);
  EXPECT_EQ(c.scenarios[0].only_base, (std::vector<std::string>{"grid.nees_mean", "x.gone"}));
  EXPECT_EQ(c.scenarios[0].only_new, (std::vector<std::string>{"x.new"}));
  const VerdictCounts n = count_verdicts(c);
  EXPECT_EQ(n.regressed, 2);
  EXPECT_EQ(n.regressed_checked, 2);
  EXPECT_EQ(comparison_exit_code(c), 1);
}

TEST(CompareOutputs, UncheckedTimingNeverFails) {
  OutputSamples base, now;
  base.scenarios = {samples("a", {{"timing_ms.total", {40, 41, 39}}, {"grid.dynamic_fpr", {0.1, 0.1}}}, {"grid.dynamic_fpr"})};
  now.scenarios = {samples("a", {{"timing_ms.total", {80, 81, 79}}, {"grid.dynamic_fpr", {0.1, 0.1}}}, {"grid.dynamic_fpr"})};
  const Comparison c = compare_outputs(base, now);
  EXPECT_EQ(count_verdicts(c).regressed, 1);
  EXPECT_EQ(count_verdicts(c).regressed_checked, 0);
  EXPECT_EQ(comparison_exit_code(c), 0);
}

TEST(CompareOutputs, NoScenarioInCommonIsBadInput) {
  OutputSamples base, now;
  base.dir = "/b";
  now.dir = "/n";
  base.scenarios = {samples("a", {}), samples("b", {})};
  now.scenarios = {samples("c", {})};
  try {
    compare_outputs(base, now);
    FAIL() << "no error";
  } catch (const CompareInputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("none in common"), std::string::npos) << what;
    EXPECT_NE(what.find("only in BASE (/b): a, b"), std::string::npos) << what;
    EXPECT_NE(what.find("only in NEW (/n): c"), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos);
  }
  now.kind = OutputSamples::Kind::sweep;
  now.scenarios = base.scenarios;
  EXPECT_THROW(compare_outputs(base, now), CompareInputError);
}

TEST(CompareOutputs, ScenarioMissingInNewIsARegression) {
  OutputSamples base, now;
  base.scenarios = {samples("a", {{"grid.dynamic_fpr", {0.1, 0.1}}}), samples("b", {})};
  now.scenarios = {samples("a", {{"grid.dynamic_fpr", {0.1, 0.1}}}), samples("c", {})};
  const Comparison c = compare_outputs(base, now);
  ASSERT_EQ(c.broken.size(), 1u);
  EXPECT_EQ(c.broken[0].scenario, "b");
  EXPECT_EQ(c.broken[0].what, "scenario of BASE missing in NEW");
  EXPECT_EQ(c.only_new, (std::vector<std::string>{"c"}));
  EXPECT_EQ(count_verdicts(c).broken, 1);
  EXPECT_EQ(comparison_exit_code(c), 1);
}

TEST(CompareOutputs, FailedRunsAndCheckedMetricsWithoutANumberAreRegressions) {
  OutputSamples base, now;
  auto with_runs = [](ScenarioSamples s, int runs, int failed) {
    s.runs = runs;
    s.failed = failed;
    for (int k = 0; k < failed; ++k) s.failures.push_back("seed " + std::to_string(k + 1) + ": error: boom");
    return s;
  };
  base.scenarios = {with_runs(samples("a", {{"grid.dynamic_fpr", {0.1, 0.1, 0.1}}, {"x.unchecked", {1, 1, 1}}},
                                      {"grid.dynamic_fpr"}), 3, 0),
                    with_runs(samples("b", {{"grid.dynamic_tpr", {0.8, 0.8}}}, {"grid.dynamic_tpr"}), 3, 1)};
  // a: every run failed; b: as many failures as BASE, but its checked metric in one run fewer.
  now.scenarios = {with_runs(samples("a", {}, {"grid.dynamic_fpr"}), 3, 3),
                   with_runs(samples("b", {{"grid.dynamic_tpr", {0.8}}}, {"grid.dynamic_tpr"}), 3, 1)};
  const Comparison c = compare_outputs(base, now);
  ASSERT_EQ(c.broken.size(), 2u);
  EXPECT_EQ(c.broken[0].scenario, "a");
  EXPECT_EQ(c.broken[0].metric, "");  // the checked metric is not named again: no run finished
  EXPECT_EQ(c.broken[0].what, "3 of 3 run(s) failed in NEW; first: seed 1: error: boom");
  EXPECT_EQ(c.broken[1].scenario, "b");
  EXPECT_EQ(c.broken[1].metric, "grid.dynamic_tpr");
  EXPECT_EQ(c.broken[1].what, "checked metric missing, null or not a number in 1 of 2 finished run(s) of NEW");
  EXPECT_EQ(comparison_exit_code(c), 1);
  // The same failures as BASE, and the same metric values: not broken.
  now.scenarios[0] = base.scenarios[0];
  now.scenarios[1] = base.scenarios[1];
  EXPECT_TRUE(compare_outputs(base, now).broken.empty());
  EXPECT_EQ(comparison_exit_code(compare_outputs(base, now)), 0);
}

fs::path scratch(const std::string& name) { return testing::scratch_dir("compare", name); }

TEST(ReadOutput, MultiSeedSuite) {
  const fs::path dir = scratch("read_multi");
  testing::write_suite(dir, {1, 2, 3},
                       {{"follow_leader",
                         {{"objects.leader.speed_mae_kmh", {1.63, 1.58, 1.65}},
                          {"grid.dynamic_fpr", {0.09, std::nullopt, 0.1}},
                          {"seed", {1, 2, 3}}},  // a run's identity, not a metric
                         {"objects.leader.speed_mae_kmh"}}});
  const OutputSamples out = read_output(dir);
  EXPECT_EQ(out.kind, OutputSamples::Kind::suite);
  ASSERT_EQ(out.scenarios.size(), 1u);
  const ScenarioSamples& s = out.scenarios[0];
  EXPECT_EQ(s.key, "follow_leader");
  EXPECT_EQ(s.seeds, (std::vector<std::uint64_t>{1, 2, 3}));
  EXPECT_EQ(s.metrics.at("objects.leader.speed_mae_kmh"), (std::vector<double>{1.63, 1.58, 1.65}));
  EXPECT_EQ(s.metrics.at("grid.dynamic_fpr"), (std::vector<double>{0.09, 0.1}));  // null left out
  EXPECT_FALSE(s.metrics.count("seed"));
  EXPECT_EQ(s.checked, (std::set<std::string>{"objects.leader.speed_mae_kmh"}));
}

TEST(ReadOutput, MultiSeedSuiteFromRunsAlone) {
  const fs::path dir = scratch("read_runs");
  testing::write_suite(dir, {4, 5}, {{"s", {{"grid.dynamic_fpr", {0.2, 0.3}}}, {}}});
  testing::json j;
  std::ifstream(dir / "summary.json") >> j;
  j["scenarios"][0].erase("metrics");
  testing::write_json(dir / "summary.json", j);
  const OutputSamples out = read_output(dir);
  EXPECT_EQ(out.scenarios[0].metrics.at("grid.dynamic_fpr"), (std::vector<double>{0.2, 0.3}));
  EXPECT_EQ(out.scenarios[0].seeds, (std::vector<std::uint64_t>{4, 5}));
}

TEST(ReadOutput, CurrentOneSeedSuite) {
  const fs::path dir = scratch("read_one_seed");
  testing::write_one_seed_suite(dir, 7,
                                {{"urban", {{"objects.flow.0.1.speed_mae_kmh", {2.5}}, {"grid.dynamic_fpr", {0.04}},
                                            {"timing_ms.total", {35.0}}}, {"grid.dynamic_fpr"}}});
  const OutputSamples out = read_output(dir);
  const ScenarioSamples& s = out.scenarios.at(0);
  EXPECT_EQ(s.metrics.at("objects.flow.0.1.speed_mae_kmh"), (std::vector<double>{2.5}));  // the id keeps its dots
  EXPECT_EQ(s.metrics.at("grid.dynamic_fpr"), (std::vector<double>{0.04}));
  EXPECT_EQ(s.metrics.at("frames"), (std::vector<double>{100}));
  EXPECT_FALSE(s.metrics.count("seed"));
  EXPECT_FALSE(s.metrics.count("scenario"));
  EXPECT_EQ(s.seeds, (std::vector<std::uint64_t>{7}));
  EXPECT_EQ(s.checked, (std::set<std::string>{"grid.dynamic_fpr"}));
  // A scenario that could not run has no metrics.json, and no values.
  testing::json j;
  std::ifstream(dir / "summary.json") >> j;
  j["scenarios"].push_back({{"name", "broken"}, {"status", "error"}, {"seconds", 0.1}, {"error", "no sumo"}});
  testing::write_json(dir / "summary.json", j);
  EXPECT_TRUE(read_output(dir).scenarios.at(0).metrics.empty());  // sorted: broken, urban
  // One that ran must have its metrics.json.
  fs::remove(dir / "urban" / "metrics.json");
  try {
    read_output(dir);
    FAIL() << "no error";
  } catch (const CompareInputError& e) {
    EXPECT_NE(std::string(e.what()).find((dir / "urban" / "metrics.json").string()), std::string::npos) << e.what();
  }
}

TEST(ReadOutput, Sweep) {
  const fs::path dir = scratch("read_sweep");
  const std::vector<std::pair<std::string, std::string>> p25 = {{"tracker.particles_per_cell", "25"}};
  const std::vector<std::pair<std::string, std::string>> p50 = {{"tracker.particles_per_cell", "50"}};
  testing::write_sweep(dir, "0123456789abcdef",
                       {{"follow_leader", p25, 1, {{"grid.dynamic_fpr", 0.1}}, {"grid.dynamic_fpr"}},
                        {"follow_leader", p25, 2, {{"grid.dynamic_fpr", 0.2}}, {"grid.dynamic_fpr"}},
                        {"follow_leader", p50, 1, {{"grid.dynamic_fpr", 0.3}}, {}},
                        {"follow_leader", p50, 2, {{"grid.dynamic_fpr", 0.4}}, {}, false}});
  // A point.json of another sweep does not count either.
  testing::write_json(dir / "points" / "1" / "point.json", {{"sweep", "ffffffffffffffff"}, {"exit_code", 0}});
  const OutputSamples out = read_output(dir);
  EXPECT_EQ(out.kind, OutputSamples::Kind::sweep);
  ASSERT_EQ(out.scenarios.size(), 2u);
  EXPECT_EQ(out.scenarios[0].key, "follow_leader [tracker.particles_per_cell=25]");
  EXPECT_EQ(out.scenarios[0].params, p25);
  EXPECT_EQ(out.scenarios[0].metrics.at("grid.dynamic_fpr"), (std::vector<double>{0.1}));
  EXPECT_EQ(out.scenarios[0].checked, (std::set<std::string>{"grid.dynamic_fpr"}));
  EXPECT_EQ(out.scenarios[1].key, "follow_leader [tracker.particles_per_cell=50]");
  EXPECT_EQ(out.scenarios[1].metrics.at("grid.dynamic_fpr"), (std::vector<double>{0.3}));
  EXPECT_EQ(out.scenarios[1].seeds, (std::vector<std::uint64_t>{1}));
}

TEST(ReadOutput, BadInputNamesTheFile) {
  const fs::path dir = scratch("read_bad");
  auto message = [](const fs::path& d) {
    try {
      read_output(d);
    } catch (const CompareInputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(dir / "missing").find("no such folder"), std::string::npos);
  fs::create_directories(dir);
  EXPECT_NE(message(dir).find((dir / "summary.json").string() + ": missing"), std::string::npos);
  std::ofstream(dir / "summary.json") << "{\"scenarios\": [";
  EXPECT_NE(message(dir).find((dir / "summary.json").string() + ": not valid JSON"), std::string::npos);
  std::ofstream(dir / "summary.json") << "{\"pass\": true}";
  EXPECT_NE(message(dir).find((dir / "summary.json").string() + ": not a pgt suite summary"), std::string::npos);
  std::ofstream(dir / "summary.json") << "{\"scenarios\": [{\"name\": \"a\"}, {\"name\": \"a\"}]}";
  fs::create_directories(dir / "a");
  std::ofstream(dir / "a" / "metrics.json") << "{\"seed\": 1}";
  EXPECT_NE(message(dir).find("'a' appears twice"), std::string::npos) << message(dir);
}

// Five seeds a side: the verdict is the rank test's, so a lag that jumps on three seeds of five
// regresses although Welch's t (p = 0.061) would call it unchanged.
TEST(CompareMetric, FiveSeedsUseTheRankTest) {
  const auto lag = row({6, 3, 3, 4, 7}, {110, 102, 107, 4, 12}, "objects.leader.speed_lag_frames");
  EXPECT_GT(*lag.p, 0.05);
  EXPECT_NEAR(*lag.p_rank, 10.0 / 252, 1e-12);
  EXPECT_EQ(lag.verdict, Verdict::regressed);
  // Constant and different on every seed: a certain change, which the ranks alone cannot show.
  const auto frames = row({6, 6, 6, 6}, {7, 7, 7, 7}, "objects.leader.speed_lag_frames");
  EXPECT_EQ(frames.verdict, Verdict::regressed);
}

}  // namespace
}  // namespace pgt::eval
