// metrics.json read back (metrics_reader.h) against what metrics_json.h writes.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "evaluation/report/metrics_json.h"
#include "evaluation/report/metrics_reader.h"
#include "tests/evaluation/test_files.h"

namespace pgt::eval {
namespace {

namespace fs = std::filesystem;

TEST(MetricsReader, NestedKeysBackFramesIncludedIdentityAndListsLeftOut) {
  const MetricsFile m = parse_metrics_json(
      R"({"scenario": "s", "frames": 400, "seed": 3, "timing_ms": {"total": 40.5}, "grid": {"nees_mean": null},
          "objects": {"car.1": {"speed_mae_kmh": 1.5}, "car.1.track": {"fragments": 2}}, "warnings": ["x"],
          "checks": [{"metric": "frames", "value": 400, "max": 500, "pass": true, "status": "pass"}]})");
  EXPECT_EQ(m.metrics, (std::map<std::string, double>{{"frames", 400},
                                                      {"objects.car.1.speed_mae_kmh", 1.5},
                                                      {"objects.car.1.track.fragments", 2},
                                                      {"timing_ms.total", 40.5}}));
  EXPECT_EQ(m.scenario, "s");
  EXPECT_EQ(m.seed, 3u);
  ASSERT_TRUE(m.checks);
  ASSERT_EQ(m.checks->size(), 1u);
  EXPECT_EQ((*m.checks)[0].metric, "frames");
  EXPECT_EQ((*m.checks)[0].value, 400.0);
  EXPECT_TRUE((*m.checks)[0].pass);
  EXPECT_EQ(m.warnings, std::vector<std::string>{"x"});
}

TEST(MetricsReader, WhatTheWriterWritesComesBackWithNonFiniteValuesAbsent) {
  RunRecord r;
  r.scenario = "follow";
  r.frames = 3;
  r.seed = 12345678901234ull;
  r.metrics = {{"timing_ms.sim", 1.5},          {"grid.nees_mean", NAN},
               {"grid.dynamic_tpr", INFINITY},  {"objects.veh.1.speed_mae_kmh", 0.9},
               {"objects.veh.1.track.fragments", 1}, {"particles.max", 1390}};
  r.checks = {{"objects.veh.1.speed_mae_kmh", 0.9, std::nullopt, 1.0, true, std::nullopt},
              {"grid.nees_mean", std::nullopt, 0.5, 2.0, false, "not yet"}};
  r.warnings = {"the ego left"};
  const MetricsFile m = parse_metrics_json(metrics_json_text(r));
  EXPECT_EQ(m.metrics, (std::map<std::string, double>{{"frames", 3},
                                                      {"objects.veh.1.speed_mae_kmh", 0.9},
                                                      {"objects.veh.1.track.fragments", 1},
                                                      {"particles.max", 1390},
                                                      {"timing_ms.sim", 1.5}}));
  EXPECT_EQ(m.seed, 12345678901234ull);
  ASSERT_TRUE(m.checks);
  ASSERT_EQ(m.checks->size(), 2u);
  EXPECT_EQ((*m.checks)[0].status, "pass");
  EXPECT_FALSE((*m.checks)[1].value);
  EXPECT_EQ((*m.checks)[1].status, "xfail");
  EXPECT_EQ(m.warnings, r.warnings);
}

TEST(MetricsReader, AbsentSeedAndChecksAreAbsentNotErrors) {
  const MetricsFile m = parse_metrics_json(R"({"seed": -1, "checks": null, "x": null, "y": "text"})");
  EXPECT_FALSE(m.seed);
  EXPECT_FALSE(m.checks);
  EXPECT_TRUE(m.metrics.empty());  // null and text are not values
}

TEST(MetricsReader, ErrorsNameTheFileAndWhatIsWrong) {
  EXPECT_THROW(parse_metrics_json("[1, 2]"), MetricsJsonError);
  EXPECT_THROW(parse_metrics_json("{"), MetricsJsonError);
  EXPECT_THROW(parse_metrics_json(R"({"x": 1e400})"), MetricsJsonError);  // beyond double: not JSON we wrote
  EXPECT_THROW(parse_metrics_json(R"({"checks": [{"value": 1, "pass": true}]})"), MetricsJsonError);
  EXPECT_THROW(parse_metrics_json(R"({"checks": {"metric": "x"}})"), MetricsJsonError);
  const fs::path dir = testing::scratch_dir("metrics_reader", "errors");
  fs::create_directories(dir);
  auto message = [](const fs::path& file) {
    try {
      read_metrics_json(file);
    } catch (const MetricsJsonError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message(dir / "missing.json"), (dir / "missing.json").string() + ": cannot read");
  std::ofstream(dir / "cut.json") << "{\"seed\": ";
  EXPECT_EQ(message(dir / "cut.json").rfind((dir / "cut.json").string() + ": not valid JSON (", 0), 0u);
  std::ofstream(dir / "list.json") << "[]";
  EXPECT_EQ(message(dir / "list.json"), (dir / "list.json").string() + ": not a metrics.json (not a JSON object)");
}

}  // namespace
}  // namespace pgt::eval
