// pgt compare end to end through its command function, on small synthetic suite and sweep folders.
#include <gtest/gtest.h>

#include "evaluation/cli/commands.h"
#include "tests/evaluation/compare/synthetic_outputs.h"
#include "tests/evaluation/test_files.h"

namespace pgt::eval {
namespace {

namespace fs = std::filesystem;
using testing::json;
using testing::SyntheticScenario;

fs::path scratch(const std::string& name) { return testing::scratch_dir("compare_command", name); }

json read_json(const fs::path& file) {
  json j;
  std::ifstream(file) >> j;
  return j;
}

// Two scenarios over three seeds: what a small multi-seed suite writes.
std::vector<SyntheticScenario> baseline() {
  return {{"follow_leader",
           {{"objects.leader.speed_mae_kmh", {1.63, 1.58, 1.65}},
            {"objects.leader.speed_lag_frames", {6, 6, 6}},
            {"objects.leader.frames_visible", {380, 380, 380}},
            {"grid.dynamic_fpr", {0.09, 0.11, 0.10}},
            {"grid.nees_mean", {2.4, 2.6, 2.5}},
            {"timing_ms.total", {40.1, 39.5, 41.0}}},
           {"objects.leader.speed_mae_kmh", "objects.leader.speed_lag_frames"}},
          {"crossing_135",
           {{"objects.crosser.speed_mae_kmh", {2.1, 2.3, 2.2}}, {"grid.dynamic_tpr", {0.8, 0.82, 0.81}}},
           {"grid.dynamic_tpr"}}};
}

void expect_outputs(const fs::path& out) {
  for (const char* f : {"compare.json", "compare.md", "compare.html"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
    EXPECT_FALSE(fs::exists(out / (std::string(f) + ".tmp"))) << f;
  }
}

TEST(CompareCommand, SuiteAgainstItselfIsUnchanged) {
  const fs::path dir = scratch("self") / "suite";
  testing::write_suite(dir, {1, 2, 3}, baseline());
  ASSERT_EQ(pgt_main({"compare", dir.string(), dir.string()}), 0);
  const fs::path out = dir / "compare";  // the default: NEW/compare
  expect_outputs(out);
  const json j = read_json(out / "compare.json");
  EXPECT_EQ(j["exit_code"], 0);
  EXPECT_EQ(j["summary"]["rows"], 8);
  EXPECT_EQ(j["summary"]["regressed"], 0);
  EXPECT_EQ(j["summary"]["improved"], 0);
  EXPECT_EQ(j["summary"]["n/a"], 1);  // frames_visible: no direction
  for (const auto& r : j["rows"]) {
    EXPECT_EQ(r["diff"], 0.0) << r["metric"];
    EXPECT_TRUE(r["verdict"] == "unchanged" || r["verdict"] == "n/a") << r["metric"];
    EXPECT_FALSE(r["significant"]) << r["metric"];
  }
  const std::string md = testing::read_text(out / "compare.md");
  EXPECT_NE(md.find("0 regressed (0 checked), 7 unchanged, 1 n/a"), std::string::npos) << md;
  // The checked metrics are listed even when unchanged; the rest is in compare.html.
  EXPECT_NE(md.find("objects.leader.speed\\_mae\\_kmh"), std::string::npos) << md;
  EXPECT_EQ(md.find("timing\\_ms.total"), std::string::npos) << md;
  EXPECT_NE(testing::read_text(out / "compare.html").find("timing_ms.total"), std::string::npos);
}

TEST(CompareCommand, CheckedRegressionExitsOne) {
  const fs::path root = scratch("regressed");
  testing::write_suite(root / "base", {1, 2, 3}, baseline());
  auto worse = baseline();
  worse[0].metrics["objects.leader.speed_mae_kmh"] = {2.03, 1.98, 2.05};  // +0.4 km/h on every seed
  worse[0].metrics["objects.leader.speed_lag_frames"] = {110, 110, 110};   // constant, and far worse
  worse[1].metrics["objects.crosser.speed_mae_kmh"] = {1.1, 1.3, 1.2};    // better, not checked
  testing::write_suite(root / "new", {1, 2, 3}, worse);
  const fs::path out = root / "cmp";
  ASSERT_EQ(pgt_main({"compare", (root / "base").string(), (root / "new").string(), "--out", out.string()}), 1);
  expect_outputs(out);
  const json j = read_json(out / "compare.json");
  EXPECT_EQ(j["exit_code"], 1);
  EXPECT_EQ(j["summary"]["regressed"], 2);
  EXPECT_EQ(j["summary"]["regressed_checked"], 2);
  EXPECT_EQ(j["summary"]["improved"], 1);
  bool seen = false;
  for (const auto& r : j["rows"]) {
    if (r["metric"] != "objects.leader.speed_mae_kmh") continue;
    seen = true;
    EXPECT_EQ(r["scenario"], "follow_leader");
    EXPECT_EQ(r["verdict"], "regressed");
    EXPECT_EQ(r["checked"], true);
    EXPECT_EQ(r["direction"], "lower");
    EXPECT_NEAR(r["diff"].get<double>(), 0.4, 1e-12);
    EXPECT_GT(r["ci95"][0].get<double>(), 0);
    EXPECT_LT(r["p"].get<double>(), 0.05);
  }
  EXPECT_TRUE(seen);
  const std::string md = testing::read_text(out / "compare.md");
  EXPECT_EQ(md.find("**pgt compare**: 2 regressed (2 checked), 1 improved"), 0u) << md;
  EXPECT_NE(md.find("| follow\\_leader | objects.leader.speed\\_lag\\_frames | 6 | 110 | +104 [104, 104] | "
                    "**regressed** (checked) |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("objects.crosser.speed\\_mae\\_kmh"), std::string::npos);  // improved: listed
  EXPECT_LT(md.find("regressed** (checked)"), md.find("**improved**"));       // regressions first
  EXPECT_NE(testing::read_text(out / "compare.html").find("<tr class=\"regressed checked\">"), std::string::npos);
}

TEST(CompareCommand, UncheckedRegressionsAndTimingExitZero) {
  const fs::path root = scratch("unchecked");
  testing::write_suite(root / "base", {1, 2, 3}, baseline());
  auto slower = baseline();
  slower[0].metrics["timing_ms.total"] = {80.1, 79.5, 81.0};
  slower[0].metrics["grid.dynamic_fpr"] = {0.19, 0.21, 0.20};
  testing::write_suite(root / "new", {1, 2, 3}, slower);
  ASSERT_EQ(pgt_main({"compare", (root / "base").string(), (root / "new").string()}), 0);
  const json j = read_json(root / "new" / "compare" / "compare.json");
  EXPECT_EQ(j["summary"]["regressed"], 2);
  EXPECT_EQ(j["summary"]["regressed_checked"], 0);
}

TEST(CompareCommand, ScenarioMissingInNewExitsOneAndIsNamed) {
  const fs::path root = scratch("mismatch");
  testing::write_suite(root / "base", {1, 2, 3}, baseline());
  auto fewer = baseline();
  fewer[1].name = "urban_mixed";
  testing::write_suite(root / "new", {1, 2, 3}, fewer);
  ::testing::internal::CaptureStdout();
  EXPECT_EQ(pgt_main({"compare", (root / "base").string(), (root / "new").string()}), 1);
  const std::string out = ::testing::internal::GetCapturedStdout();
  EXPECT_NE(out.find("1 broken in NEW"), std::string::npos) << out;
  const std::string md = testing::read_text(root / "new" / "compare" / "compare.md");
  EXPECT_NE(md.find("- **crossing\\_135**: scenario of BASE missing in NEW"), std::string::npos) << md;
  EXPECT_NE(md.find("Only in NEW (not compared): urban\\_mixed"), std::string::npos) << md;
}

TEST(CompareCommand, NoScenarioInCommonExitsTwoAndWritesNothing) {
  const fs::path root = scratch("disjoint");
  testing::write_suite(root / "base", {1, 2, 3}, baseline());
  auto other = baseline();
  other[0].name = "urban_mixed";
  other[1].name = "highway";
  testing::write_suite(root / "new", {1, 2, 3}, other);
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(pgt_main({"compare", (root / "base").string(), (root / "new").string()}), 2);
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("only in BASE (" + (root / "base").string() + "): crossing_135, follow_leader"), std::string::npos) << err;
  EXPECT_NE(err.find("only in NEW (" + (root / "new").string() + "): highway, urban_mixed"), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_FALSE(fs::exists(root / "new" / "compare"));
}

TEST(CompareCommand, BadInputExitsTwoAndWritesNothing) {
  const fs::path root = scratch("bad");
  testing::write_suite(root / "good", {1, 2, 3}, baseline());
  fs::create_directories(root / "empty");
  const fs::path out = root / "cmp";
  auto run = [&](const std::vector<std::string>& args) {
    ::testing::internal::CaptureStderr();
    std::vector<std::string> argv = {"compare"};
    argv.insert(argv.end(), args.begin(), args.end());
    const int code = pgt_main(argv);
    const std::string err = ::testing::internal::GetCapturedStderr();
    EXPECT_FALSE(fs::exists(out));
    return std::make_pair(code, err);
  };
  // A folder without summary.json, on either side.
  auto [code, err] = run({(root / "empty").string(), (root / "good").string(), "--out", out.string()});
  EXPECT_EQ(code, 2);
  EXPECT_NE(err.find((root / "empty" / "summary.json").string()), std::string::npos) << err;
  EXPECT_EQ(run({(root / "good").string(), (root / "empty").string(), "--out", out.string()}).first, 2);
  EXPECT_EQ(run({(root / "nowhere").string(), (root / "good").string(), "--out", out.string()}).first, 2);
  // Unreadable JSON names the file.
  fs::create_directories(root / "broken");
  std::ofstream(root / "broken" / "summary.json") << "{\"scenarios\": [}";
  std::tie(code, err) = run({(root / "good").string(), (root / "broken").string(), "--out", out.string()});
  EXPECT_EQ(code, 2);
  EXPECT_NE(err.find((root / "broken" / "summary.json").string() + ": not valid JSON"), std::string::npos) << err;
  // A suite against a sweep.
  testing::write_sweep(root / "sweep", "0123456789abcdef", {{"follow_leader", {{"k", "1"}}, 1, {{"grid.dynamic_fpr", 0.1}}, {}}});
  EXPECT_EQ(run({(root / "good").string(), (root / "sweep").string(), "--out", out.string()}).first, 2);
  // Usage.
  EXPECT_EQ(run({(root / "good").string()}).first, 2);
  EXPECT_EQ(run({(root / "good").string(), (root / "good").string(), "--out"}).first, 2);
  EXPECT_EQ(run({(root / "good").string(), (root / "good").string(), "--bogus", out.string()}).first, 2);
  EXPECT_EQ(pgt_main({"compare", "--help"}), 0);
}

TEST(CompareCommand, CurrentOneSeedSuites) {
  const fs::path root = scratch("one_seed");
  testing::write_one_seed_suite(root / "base", 1, baseline());
  ASSERT_EQ(pgt_main({"compare", (root / "base").string(), (root / "base").string(), "--out", (root / "self").string()}), 0);
  const json self = read_json(root / "self" / "compare.json");
  EXPECT_EQ(self["summary"]["rows"], 10);  // baseline's 8 metrics, plus each scenario's frames
  EXPECT_EQ(self["summary"]["unchanged"], 7);
  EXPECT_EQ(self["summary"]["n/a"], 3);  // frames_visible and the two frames
  // A worse checked value on the one seed: "changed", untested, and no failure.
  auto worse = baseline();
  worse[0].metrics["objects.leader.speed_mae_kmh"] = {3.0};
  testing::write_one_seed_suite(root / "new", 1, worse);
  ASSERT_EQ(pgt_main({"compare", (root / "base").string(), (root / "new").string()}), 0);
  const json j = read_json(root / "new" / "compare" / "compare.json");
  EXPECT_EQ(j["summary"]["changed"], 1);
  for (const auto& r : j["rows"]) {
    if (r["metric"] != "objects.leader.speed_mae_kmh") continue;
    EXPECT_EQ(r["verdict"], "changed");
    EXPECT_EQ(r["checked"], true);
    EXPECT_TRUE(r["ci95"].is_null());
    EXPECT_EQ(r["n_base"], 1);
  }
  EXPECT_NE(testing::read_text(root / "new" / "compare" / "compare.md").find("1 changed (n=1, untested)"),
            std::string::npos);
}

TEST(CompareCommand, Sweeps) {
  const fs::path root = scratch("sweeps");
  const std::vector<std::pair<std::string, std::string>> n25 = {{"tracker.particles_per_cell", "25"}};
  const std::vector<std::pair<std::string, std::string>> n50 = {{"tracker.particles_per_cell", "50"}};
  auto sweep = [&](const fs::path& dir, double shift) {
    std::vector<testing::SyntheticPoint> points;
    for (const auto& params : {n25, n50})
      for (std::uint64_t seed : {1, 2, 3})
        points.push_back({"follow_leader", params, seed,
                          {{"grid.dynamic_fpr", 0.1 + 0.01 * static_cast<double>(seed) + (params == n50 ? shift : 0.0)}},
                          {"grid.dynamic_fpr"}});
    testing::write_sweep(dir, "0123456789abcdef", points);
  };
  sweep(root / "base", 0.0);
  sweep(root / "new", 0.2);  // worse at 50 particles per cell only
  ASSERT_EQ(pgt_main({"compare", (root / "base").string(), (root / "new").string()}), 1);
  const json j = read_json(root / "new" / "compare" / "compare.json");
  EXPECT_EQ(j["kind"], "sweep");
  ASSERT_EQ(j["rows"].size(), 4u);  // two (scenario, parameters) pairs x (dynamic_fpr, frames)
  for (const auto& r : j["rows"]) {
    if (r["metric"] != "grid.dynamic_fpr") continue;
    const bool at50 = r["scenario"] == "follow_leader [tracker.particles_per_cell=50]";
    EXPECT_EQ(r["verdict"], at50 ? "regressed" : "unchanged") << r["scenario"];
    EXPECT_EQ(r["n_base"], 3);
  }
}

TEST(CompareCommand, UserTextIsEscaped) {
  const fs::path root = scratch("escape");
  std::vector<SyntheticScenario> s = {{"<b>a&b|c</b>", {{"objects.<img src=x>.speed_mae_kmh", {1, 1.1, 1.2}}},
                                       {"objects.<img src=x>.speed_mae_kmh"}}};
  testing::write_suite(root / "base", {1, 2, 3}, s);
  ASSERT_EQ(pgt_main({"compare", (root / "base").string(), (root / "base").string()}), 0);
  const std::string html = testing::read_text(root / "base" / "compare" / "compare.html");
  EXPECT_EQ(html.find("<b>a&b"), std::string::npos);
  EXPECT_EQ(html.find("<img"), std::string::npos);
  EXPECT_NE(html.find("&lt;b&gt;a&amp;b|c&lt;/b&gt;"), std::string::npos);
  EXPECT_NE(html.find("objects.&lt;img src=x&gt;.speed_mae_kmh"), std::string::npos);
  const std::string md = testing::read_text(root / "base" / "compare" / "compare.md");
  EXPECT_NE(md.find("&lt;b&gt;a&b\\|c&lt;/b&gt;"), std::string::npos) << md;
  EXPECT_EQ(md.find("<img"), std::string::npos) << md;
  EXPECT_EQ(read_json(root / "base" / "compare" / "compare.json")["rows"][0]["scenario"], "<b>a&b|c</b>");
}

}  // namespace
}  // namespace pgt::eval
