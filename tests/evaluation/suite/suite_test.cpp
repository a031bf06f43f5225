// The suite's rules on exact values (judge_check), and whole suites of two seeds on a copy of
// follow_leader (10 frames, run by the real pgt binary) with checks made to pass, fail, fail as
// expected and pass unexpectedly.
#include "evaluation/suite/suite.h"

#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "evaluation/io/process.h"
#include "tests/evaluation/test_files.h"

namespace pgt::eval {
namespace {

namespace fs = std::filesystem;
const fs::path kPgt = fs::path(PGT_BINARY_DIR) / "pgt";
const fs::path kScenarios = fs::path(PGT_SOURCE_DIR) / "scenarios";

CheckSpec check(std::optional<double> min, std::optional<double> max, CheckOver over,
                std::optional<std::string> expect_fail = std::nullopt) {
  CheckSpec c;
  c.metric = "objects.a.speed_mae_kmh";
  c.min = min;
  c.max = max;
  c.over = over;
  c.expect_fail = expect_fail;
  return c;
}

TEST(JudgeCheck, EachStatisticOverTheSeeds) {
  const std::vector<std::optional<double>> v = {0.5, 0.8, 3.0, 0.9, 0.7};
  auto median = judge_check(check({}, 1.0, CheckOver::kMedian), v);
  EXPECT_DOUBLE_EQ(*median.value, 0.8);
  EXPECT_TRUE(median.pass);
  EXPECT_EQ(median.passes, (std::vector<bool>{true, true, false, true, true}));
  auto mean = judge_check(check({}, 1.0, CheckOver::kMean), v);
  EXPECT_DOUBLE_EQ(*mean.value, 1.18);
  EXPECT_FALSE(mean.pass);
  auto worst = judge_check(check({}, 1.0, CheckOver::kWorst), v);
  EXPECT_DOUBLE_EQ(*worst.value, 3.0);
  EXPECT_FALSE(worst.pass);
  auto every = judge_check(check({}, 5.0, CheckOver::kEvery), v);
  EXPECT_TRUE(every.pass);
  EXPECT_DOUBLE_EQ(*every.value, 3.0);
}

TEST(JudgeCheck, WorstOfTwoBoundsIsTheFarthestPastEither) {
  const auto c = judge_check(check(133.8, 136.2, CheckOver::kWorst), {{135.0}, {133.0}, {136.5}});
  EXPECT_DOUBLE_EQ(*c.value, 133.0);  // 0.8 below the minimum, against 0.3 above the maximum
  EXPECT_FALSE(c.pass);
}

TEST(JudgeCheck, MissingValues) {
  // median and mean use the seeds that have a value; worst and every need all of them.
  EXPECT_TRUE(judge_check(check({}, 1.0, CheckOver::kMedian), {{0.5}, std::nullopt, {0.7}}).pass);
  EXPECT_FALSE(judge_check(check({}, 1.0, CheckOver::kEvery), {{0.5}, std::nullopt, {0.7}}).pass);
  const auto none = judge_check(check({}, 1.0, CheckOver::kMedian), {std::nullopt, std::nullopt});
  EXPECT_FALSE(none.pass);
  EXPECT_FALSE(none.value.has_value());
}

TEST(JudgeCheck, ExpectedFailures) {
  const auto xfail = judge_check(check({}, 1.0, CheckOver::kMedian, "ramps lag"), {{2.0}, {3.0}});
  EXPECT_EQ(xfail.status(), "xfail");
  EXPECT_FALSE(xfail.unexpected_failure());
  const auto xpass = judge_check(check({}, 1.0, CheckOver::kMedian, "ramps lag"), {{0.2}, {0.3}});
  EXPECT_EQ(xpass.status(), "xpass");
  EXPECT_FALSE(xpass.unexpected_failure());
  const auto fail = judge_check(check({}, 1.0, CheckOver::kMedian), {{2.0}, {3.0}});
  EXPECT_EQ(fail.status(), "fail");
  EXPECT_TRUE(fail.unexpected_failure());
}

// A scenario folder holding a copy of follow_leader whose checks are `checks` (YAML lines).
fs::path scenario_copy(const std::string& name, const std::string& checks) {
  const fs::path root = testing::scratch_dir("suite", name) / "scenarios";
  const fs::path dir = root / "follow_leader";
  fs::create_directories(dir);
  for (const auto& entry : fs::directory_iterator(kScenarios / "follow_leader"))
    if (entry.path().filename() != "scenario.yaml") fs::copy_file(entry.path(), dir / entry.path().filename());
  std::ifstream in(kScenarios / "follow_leader" / "scenario.yaml");
  std::ofstream out(dir / "scenario.yaml");
  std::string line;
  bool in_checks = false;
  while (std::getline(in, line)) {
    if (line.rfind("checks:", 0) == 0) {
      in_checks = true;
      out << "checks:\n" << checks;
      continue;
    }
    // The old checks, their continuation lines and the comments between them.
    if (in_checks && (line.rfind(" ", 0) == 0 || line.rfind("#", 0) == 0)) continue;
    in_checks = false;
    out << line << "\n";
  }
  return root;
}

int run_pgt_suite(const fs::path& scenarios, const fs::path& out) {
  return wait_process(spawn_process({{kPgt.string(), "suite", scenarios.string(), "--seeds", "1-2", "-j", "2",
                                      "--frames", "10", "--no-report", "--out", out.string()},
                                     out.string() + ".log", out.string() + ".log"}));
}

TEST(Suite, ExpectedFailuresDoNotFailTheSuiteAndShowAsSkipped) {
  const fs::path scenarios = scenario_copy(
      "expected", "  - { metric: objects.leader.frames_visible, min: 1 }\n"
                  "  - { metric: objects.leader.speed_mae_kmh, max: -1, expect_fail: \"no error is negative\" }\n"
                  "  - { metric: objects.leader.frames_visible, max: 1000, over: every, expect_fail: \"passes\" }\n");
  const fs::path out = scenarios.parent_path() / "out";
  ASSERT_EQ(run_pgt_suite(scenarios, out), 0) << testing::read_text(out.string() + ".log");

  const auto summary = nlohmann::json::parse(testing::read_text(out / "summary.json"));
  EXPECT_EQ(summary["seeds"], nlohmann::json::array({1, 2}));
  const auto& s = summary["scenarios"][0];
  EXPECT_EQ(s["name"], "follow_leader");
  ASSERT_EQ(s["runs"].size(), 2u);
  EXPECT_EQ(s["runs"][1]["dir"], "follow_leader/seed_2");
  EXPECT_EQ(s["checks"][0]["status"], "pass");
  EXPECT_EQ(s["checks"][1]["status"], "xfail");
  EXPECT_EQ(s["checks"][2]["status"], "xpass");
  EXPECT_EQ(s["checks"][1]["values"].size(), 2u);
  const auto& visible = s["metrics"]["objects.leader.frames_visible"];
  EXPECT_EQ(visible["n"], 2);
  EXPECT_EQ(visible["values"].size(), 2u);
  for (const char* key : {"mean", "std", "median", "min", "max", "ci95"}) EXPECT_TRUE(visible.contains(key)) << key;

  const std::string junit = testing::read_text(out / "junit.xml");
  EXPECT_NE(junit.find("<skipped message=\"expected failure: no error is negative"), std::string::npos) << junit;
  EXPECT_NE(junit.find("failures=\"0\""), std::string::npos) << junit;
  const std::string page = testing::read_text(out / "report.html");
  EXPECT_NE(page.find("<svg"), std::string::npos);
  EXPECT_NE(page.find("xfail"), std::string::npos);
}

TEST(Suite, AnUnexpectedFailureExitsOne) {
  const fs::path scenarios =
      scenario_copy("unexpected", "  - { metric: objects.leader.speed_mae_kmh, max: -1 }\n");
  const fs::path out = scenarios.parent_path() / "out";
  EXPECT_EQ(run_pgt_suite(scenarios, out), 1) << testing::read_text(out.string() + ".log");
  const std::string junit = testing::read_text(out / "junit.xml");
  EXPECT_NE(junit.find("failures=\"1\""), std::string::npos) << junit;
}

TEST(Suite, BadCheckKeysAreExitTwoNamingTheLine) {
  const fs::path scenarios = scenario_copy("bad_over", "  - { metric: grid.dynamic_fpr, max: 1, over: typical }\n");
  const fs::path out = scenarios.parent_path() / "out";
  EXPECT_EQ(run_pgt_suite(scenarios, out), 2);
  const std::string log = testing::read_text(out.string() + ".log");
  EXPECT_NE(log.find("checks.over"), std::string::npos) << log;
  EXPECT_NE(log.find("scenario.yaml:"), std::string::npos) << log;
}

}  // namespace
}  // namespace pgt::eval
