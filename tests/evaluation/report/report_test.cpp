// metrics.json, frames.csv, the gnuplot plots, report.html and the video on a small hand-made
// RunRecord whose every number is known.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "evaluation/report/metrics_json.h"
#include "evaluation/report/report.h"

namespace pgt::eval {
namespace {
namespace fs = std::filesystem;

std::string read(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

// A fresh directory per test, removed afterwards.
class ReportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / (std::string("pgt_report_test_") + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

// 40 frames at 20 Hz: a leader at 10 m/s (visible throughout, grid estimate converging, motion
// orientation 90°), a pole "pole.1" visible in 12 frames (plotted), a pedestrian in 5 (not).
RunRecord sample_record() {
  RunRecord r;
  r.scenario = "unit";
  r.frames = 40;
  r.seed = 7;
  r.settings = {{"tracker.particles_per_cell", "50"}, {"sensor", "stereo"}};
  for (int k = 0; k < 40; ++k) {
    FrameSummary s;
    s.frame = k;
    s.time_s = 0.05 * k;
    s.ego_speed_mps = 10.0;
    s.particles = static_cast<std::size_t>(1000 + 10 * k);
    s.sim_ms = 1, s.render_ms = 4, s.stereo_ms = 28, s.measurement_ms = 2, s.tracking_ms = 20, s.reconstruction_ms = 5;
    s.total_ms = 61;
    r.frame_summaries.push_back(s);

    ObjectFrame o;
    o.frame = k;
    o.time_s = s.time_s;
    o.visible = true;
    o.truth_cells = 200;
    o.truth_speed_mps = 10.0;
    o.truth_orientation_deg = 90.0;
    o.x_m = 0, o.z_m = 12;
    o.grid_speed_mps = k < 10 ? 1.0 * k : 10.0 + 0.1 * ((k % 3) - 1);
    o.grid_orientation_deg = 90.0;
    o.cuboid_speed_mps = 9.9;
    if (k >= 5) o.motion_orientation_deg = k % 2 ? 88.0 : 92.0;
    o.geometry_orientation_deg = k % 2 ? 85.0 : 95.0;
    r.objects["leader"].frames.push_back(o);

    if (k >= 20 && k < 32) {
      ObjectFrame p;
      p.frame = k;
      p.time_s = s.time_s;
      p.visible = true;
      p.truth_orientation_deg = 0;
      p.grid_speed_mps = 0.2;
      r.objects["pole.1"].frames.push_back(p);
    }
    if (k < 5) {
      ObjectFrame q;
      q.frame = k;
      q.time_s = s.time_s;
      q.visible = true;
      q.truth_speed_mps = 1.4;
      r.objects["ped"].frames.push_back(q);
    }
  }
  r.objects["leader"].id = "leader";
  r.objects["leader"].type = "vehicle";
  r.objects["pole.1"].id = "pole.1";
  r.objects["pole.1"].type = "static_obstacle";
  r.objects["ped"].id = "ped";
  r.objects["ped"].type = "pedestrian";
  r.metrics = {{"timing_ms.sim", 1.0},
               {"timing_ms.total", 61.25},
               {"particles.mean", 1195.0},
               {"particles.max", 1390.0},
               {"grid.nees_mean", NAN},
               {"grid.velocity_rmse_mps", 0.4321987},
               {"measurement.precision", 0.91},
               {"objects.leader.speed_mae_kmh", 0.36},
               {"objects.leader.speed_lag_frames", 10},
               {"objects.pole.1.speed_mae_kmh", 0.72},
               {"objects.pole.1.frames_visible", 12}};
  r.checks = {{"objects.leader.speed_mae_kmh", 0.36, std::nullopt, 1.0, true},
              {"objects.pole.1.speed_lag_frames", std::nullopt, 0.0, std::nullopt, false}};
  return r;
}

TEST(MetricsJson, ExactTextForASmallRecord) {
  RunRecord r;
  r.scenario = "follow \"leader\"";
  r.frames = 3;
  r.seed = 12345678901234ull;
  r.metrics = {{"timing_ms.sim", 1.5},
               {"timing_ms.total", 40.123456789},
               {"grid.nees_mean", NAN},
               {"grid.dynamic_tpr", INFINITY},
               {"objects.veh.1.speed_mae_kmh", 0.9},
               {"objects.veh.1.frames_visible", 300},
               {"objects.leader.speed_lag_frames", 10}};
  r.checks = {{"objects.leader.speed_lag_frames", 10.0, std::nullopt, 10.0, true},
              {"grid.nees_mean", std::nullopt, 0.5, 2.0, false}};
  r.warnings = {"the ego 'x' saw no actor in 3 frames; try --ego auto or another --ego ID"};
  const std::string expected = R"({
  "scenario": "follow \"leader\"",
  "frames": 3,
  "seed": 12345678901234,
  "grid": { "dynamic_tpr": null, "nees_mean": null },
  "objects": { "leader": { "speed_lag_frames": 10 }, "veh.1": { "frames_visible": 300, "speed_mae_kmh": 0.9 } },
  "timing_ms": { "sim": 1.5, "total": 40.1235 },
  "checks": [
    {"metric": "objects.leader.speed_lag_frames", "value": 10, "max": 10, "pass": true, "status": "pass"},
    {"metric": "grid.nees_mean", "value": null, "min": 0.5, "max": 2, "pass": false, "status": "fail"}
  ],
  "warnings": ["the ego 'x' saw no actor in 3 frames; try --ego auto or another --ego ID"]
})";
  const auto written = nlohmann::ordered_json::parse(metrics_json_text(r));
  EXPECT_EQ(written, nlohmann::ordered_json::parse(expected)) << written.dump(2);
  // scenario, frames and seed first, checks and warnings last; integral values as integers.
  std::vector<std::string> keys;
  for (const auto& [key, value] : written.items()) keys.push_back(key);
  EXPECT_EQ(keys, (std::vector<std::string>{"scenario", "frames", "seed", "grid", "objects", "timing_ms", "checks", "warnings"}));
  EXPECT_TRUE(written["objects"]["veh.1"]["frames_visible"].is_number_integer());
}

TEST(MetricsJson, NoChecksAndEmptyMetrics) {
  RunRecord r;
  r.scenario = "x";
  EXPECT_EQ(nlohmann::ordered_json::parse(metrics_json_text(r)),
            nlohmann::ordered_json::parse(R"({"scenario": "x", "frames": 0, "seed": 0, "checks": [], "warnings": []})"));
}

TEST(MetricsJson, KeyThatIsBothValueAndPrefixIsAnError) {
  RunRecord r;
  r.metrics = {{"grid", 1.0}, {"grid.nees_mean", 2.0}};
  EXPECT_THROW(metrics_json_text(r), std::runtime_error);
  r.metrics = {{"grid..x", 1.0}};
  EXPECT_THROW(metrics_json_text(r), std::runtime_error);
  r.metrics = {{"seed", 1.0}};
  EXPECT_THROW(metrics_json_text(r), std::runtime_error);
}

TEST(MetricsJson, NumbersAndStrings) {
  EXPECT_EQ(json_value(-0.0).dump(), "0");
  EXPECT_EQ(json_value(-3.0).dump(), "-3");
  EXPECT_EQ(json_value(0.000123456789).dump(), "0.000123457");
  EXPECT_EQ(json_value(1e20).dump(), "1e+20");
  EXPECT_EQ(json_value(-INFINITY).dump(), "null");
  RunRecord r;
  r.scenario = "a\\b\n\x01";
  EXPECT_NE(metrics_json_text(r).find(R"("a\\b\n\u0001")"), std::string::npos) << metrics_json_text(r);
}

TEST_F(ReportTest, MetricsJsonFileIsWrittenAtomically) {
  const RunRecord r = sample_record();
  write_metrics_json(r, dir_ / "metrics.json");
  EXPECT_EQ(read(dir_ / "metrics.json"), metrics_json_text(r));
  EXPECT_FALSE(fs::exists(dir_ / "metrics.json.tmp"));
  EXPECT_THROW(write_metrics_json(r, dir_ / "missing_dir" / "metrics.json"), std::runtime_error);
}

TEST_F(ReportTest, FramesCsvHasOneRowPerFrameAndObject) {
  RunRecord r = sample_record();
  r.objects["a,b"] = ObjectSeries{"a,b", "vehicle", {ObjectFrame{}}};
  write_frames_csv(r, dir_ / "frames.csv");
  const std::string csv = read(dir_ / "frames.csv");
  std::istringstream lines(csv);
  std::string header, line;
  std::getline(lines, header);
  EXPECT_EQ(header,
            "frame,time_s,id,type,visible,truth_cells,x_m,z_m,truth_speed_kmh,truth_speed_mps,truth_orientation_deg,"
            "grid_speed_kmh,grid_speed_mps,grid_orientation_deg,cuboid_speed_kmh,cuboid_speed_mps,"
            "motion_orientation_deg,geometry_orientation_deg,ego_speed_kmh,track_id,track_speed_kmh,track_orientation_deg");
  int rows = 0;
  std::vector<std::string> all;
  while (std::getline(lines, line)) all.push_back(line), ++rows;
  EXPECT_EQ(rows, 40 + 12 + 5 + 1);
  // Frame 0 first, objects by id: "a,b" (quoted), leader, ped.
  ASSERT_GE(all.size(), 3u);
  EXPECT_EQ(all[0].substr(0, 17), "0,0.000000,\"a,b\",");
  EXPECT_EQ(all[1],
            "0,0.000000,leader,vehicle,1,200,0.000000,12.000000,36.000000,10.000000,90.000000,0.000000,0.000000,"
            "90.000000,35.640000,9.900000,,95.000000,36.000000,,,");  // no track
  EXPECT_EQ(all[2].substr(0, 26), "0,0.000000,ped,pedestrian,");
  // The pedestrian has no estimates: empty cells.
  EXPECT_NE(all[2].find(",,,,,,,,"), std::string::npos);
  // Frame 20 carries the pole, after the leader.
  EXPECT_NE(csv.find("\n20,1.000000,leader,"), std::string::npos);
  EXPECT_NE(csv.find("\n20,1.000000,pole.1,static_obstacle,1,"), std::string::npos);
}

TEST_F(ReportTest, TracksCsvHasOneRowPerFrameAndReportedTrack) {
  RunRecord r = sample_record();
  TrackFrame matched;
  matched.id = 3, matched.truth_id = "leader", matched.x_m = 0.5, matched.z_m = 12, matched.vz_mps = 10;
  matched.speed_mps = 10, matched.speed_sigma_mps = 0.5, matched.orientation_deg = 90, matched.length_m = 4.5;
  matched.width_m = 1.8, matched.age = 7, matched.hits = 6, matched.moving = true;
  TrackFrame ghost;
  ghost.id = 1, ghost.truth_id = "a,b", ghost.coasting = true;
  r.frame_summaries[2].tracks = {matched, ghost};  // out of id order: written by id
  write_tracks_csv(r, dir_ / "tracks.csv");
  const std::string csv = read(dir_ / "tracks.csv");
  EXPECT_EQ(csv,
            "frame,time_s,track_id,status,truth_id,x_m,z_m,vx_mps,vz_mps,speed_kmh,speed_sigma_kmh,orientation_deg,"
            "length_m,width_m,age,hits,moving\n"
            "2,0.100000,1,coasting,\"a,b\",0.000000,0.000000,0.000000,0.000000,0.000000,0.000000,0.000000,0.000000,"
            "0.000000,0,0,0\n"
            "2,0.100000,3,confirmed,leader,0.500000,12.000000,0.000000,10.000000,36.000000,1.800000,90.000000,"
            "4.500000,1.800000,7,6,1\n");
}

TEST(SanitizeId, KeepsSafeCharacters) {
  EXPECT_EQ(sanitize_id("veh.1/a b"), "veh_1_a_b");
  EXPECT_EQ(sanitize_id("Leader-2_x"), "Leader-2_x");
  EXPECT_EQ(sanitize_id(""), "_");
}

TEST_F(ReportTest, PlotsAreRealImagesAndNoTemporariesRemain) {
  const auto plots = write_plots(sample_record(), dir_);
  std::vector<std::string> names;
  for (const auto& p : plots) names.push_back(p.filename().string());
  // ped is visible in 5 frames only; the pole has no motion orientation.
  EXPECT_EQ(names, (std::vector<std::string>{"speed_leader.png", "orientation_leader.png", "speed_pole_1.png",
                                             "timing.png", "particles.png"}));
  for (const auto& p : plots) {
    const cv::Mat image = cv::imread(p.string(), cv::IMREAD_COLOR);
    ASSERT_FALSE(image.empty()) << p;
    EXPECT_GE(image.cols, 800) << p;
    EXPECT_GE(image.rows, 300) << p;
    EXPECT_GT(fs::file_size(p), 10000u) << p;
    // A plot has many colours, not a blank page.
    cv::Mat grey;
    image.convertTo(grey, CV_32F);
    cv::Scalar mean, stddev;
    cv::meanStdDev(grey.reshape(1), mean, stddev);
    EXPECT_GT(stddev[0], 10.0) << p;
  }
  for (const auto& entry : fs::directory_iterator(dir_)) EXPECT_EQ(entry.path().extension(), ".png") << entry.path();
}

TEST_F(ReportTest, CollidingFileNamesAreNumbered) {
  RunRecord r;
  r.scenario = "names";
  const ObjectSeries base = sample_record().objects.at("pole.1");
  r.objects["a.b"] = base;
  r.objects["a_b"] = base;
  const auto plots = write_plots(r, dir_);
  ASSERT_EQ(plots.size(), 2u);  // no frame summaries: no timing or particle plots
  EXPECT_EQ(plots[0].filename(), "speed_a_b.png");    // "a.b" sorts first
  EXPECT_EQ(plots[1].filename(), "speed_a_b_2.png");
}

TEST_F(ReportTest, PlotColoursShowEachSeries) {
  // The speed plot draws the grid estimate in green (#2ca02c) and the ego in blue (#1f5fbf).
  const auto plots = write_plots(sample_record(), dir_);
  const cv::Mat image = cv::imread((dir_ / "speed_leader.png").string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty());
  auto has_colour = [&](int b, int g, int r) {
    for (int y = 0; y < image.rows; ++y)
      for (int x = 0; x < image.cols; ++x) {
        const auto& p = image.at<cv::Vec3b>(y, x);
        if (std::abs(p[0] - b) < 8 && std::abs(p[1] - g) < 8 && std::abs(p[2] - r) < 8) return true;
      }
    return false;
  };
  EXPECT_TRUE(has_colour(0x2c, 0xa0, 0x2c));
  EXPECT_TRUE(has_colour(0xbf, 0x5f, 0x1f));
}

TEST_F(ReportTest, MissingGnuplotIsAClearError) {
  const std::string path = std::getenv("PATH") ? std::getenv("PATH") : "";
  setenv("PATH", (dir_ / "no_tools").c_str(), 1);
  try {
    write_plots(sample_record(), dir_);
    setenv("PATH", path.c_str(), 1);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    setenv("PATH", path.c_str(), 1);
    EXPECT_NE(std::string(e.what()).find("gnuplot not found"), std::string::npos) << e.what();
  }
  for (const auto& entry : fs::directory_iterator(dir_)) ADD_FAILURE() << "left behind: " << entry.path();
}

TEST_F(ReportTest, ReportHtmlIsSelfContained) {
  const RunRecord r = sample_record();
  const auto plots = write_plots(r, dir_);
  // Panels given by file name relative to the report (as pgt run does), the video too.
  cv::imwrite((dir_ / "panel_3.png").string(), cv::Mat(60, 80, CV_8UC3, cv::Scalar(0, 0, 255)));
  const fs::path page = write_report_html(r, dir_, plots, {"panel_3.png"}, fs::path("panels.mp4"));
  EXPECT_EQ(page, dir_ / "report.html");
  const std::string html = read(page);
  EXPECT_EQ(count(html, "data:image/png;base64,"), plots.size() + 1);
  EXPECT_NE(html.find("<td>objects.leader.speed_mae_kmh</td><td class=\"num\">0.36</td><td class=\"num\">&le; 1</td>"
                      "<td class=\"pass\">pass</td>"),
            std::string::npos);
  EXPECT_NE(html.find("<td>objects.pole.1.speed_lag_frames</td><td class=\"num\">not computed</td>"
                      "<td class=\"num\">&ge; 0</td><td class=\"fail\">fail</td>"),
            std::string::npos);
  EXPECT_NE(html.find("1 of 2 checks fail"), std::string::npos);
  // Per-object columns from the objects.<id>.* keys, ids with dots kept whole.
  EXPECT_NE(html.find("<th>frames_visible</th><th>speed_lag_frames</th><th>speed_mae_kmh</th>"), std::string::npos);
  EXPECT_NE(html.find("<td>pole.1</td><td>static_obstacle</td>"), std::string::npos);
  EXPECT_NE(html.find("velocity_rmse_mps</td><td class=\"num\">0.4322"), std::string::npos);
  EXPECT_NE(html.find("nees_mean</td><td class=\"num\">&ndash;"), std::string::npos);  // NaN
  EXPECT_NE(html.find("<video controls preload=\"metadata\" src=\"panels.mp4\">"), std::string::npos);
  EXPECT_NE(html.find("<td>tracker.particles_per_cell</td><td>50</td>"), std::string::npos);
  // No external resources.
  EXPECT_EQ(html.find("http://"), std::string::npos);
  EXPECT_EQ(html.find("https://"), std::string::npos);
}

TEST_F(ReportTest, ReportEscapesText) {
  RunRecord r;
  r.scenario = "<b>&";
  r.metrics = {{"objects.<x>.speed_mae_kmh", 1.0}};
  const std::string html = read(write_report_html(r, dir_, {}, {}, std::nullopt));
  EXPECT_NE(html.find("&lt;b&gt;&amp;"), std::string::npos);
  EXPECT_NE(html.find("<td>&lt;x&gt;</td>"), std::string::npos);
  EXPECT_EQ(html.find("<b>&"), std::string::npos);
  EXPECT_EQ(html.find("<video"), std::string::npos);
}

TEST_F(ReportTest, WarningsAreShownEscapedAboveTheChecks) {
  RunRecord r = sample_record();
  const std::string clean = read(write_report_html(r, dir_, {}, {}, std::nullopt));
  EXPECT_EQ(clean.find("<h2>Warnings</h2>"), std::string::npos) << "no warnings, no section";
  r.warnings = {"the ego 'ego' reached the end of its route at t=4.7 s; the run ends after 93 frames", "a <b> & c"};
  const std::string html = read(write_report_html(r, dir_, {}, {}, std::nullopt));
  const auto section = html.find("<h2>Warnings</h2>");
  ASSERT_NE(section, std::string::npos);
  EXPECT_LT(section, html.find("<h2>Checks</h2>"));
  EXPECT_NE(html.find("<li>the ego &#39;ego&#39; reached the end of its route at t=4.7 s; the run ends after 93 frames</li>"),
            std::string::npos)
      << html.substr(section, 400);
  EXPECT_NE(html.find("<li>a &lt;b&gt; &amp; c</li>"), std::string::npos);
}

TEST_F(ReportTest, VideoFromOddSizedFrames) {
  fs::create_directories(dir_ / "frames");
  for (int k = 0; k < 6; ++k) {
    char name[16];
    std::snprintf(name, sizeof name, "%05d.png", k);
    cv::imwrite((dir_ / "frames" / name).string(), cv::Mat(75, 101, CV_8UC3, cv::Scalar(40 * k, 100, 200)));
  }
  const fs::path mp4 = write_video(dir_ / "frames" / "%05d.png", dir_ / "panels.mp4", 10.0);
  EXPECT_EQ(mp4, dir_ / "panels.mp4");
  const std::string bytes = read(mp4);
  ASSERT_GT(bytes.size(), 100u);
  EXPECT_EQ(bytes.substr(4, 4), "ftyp");  // an MP4 container
  EXPECT_FALSE(fs::exists(dir_ / "panels.mp4.tmp"));
  EXPECT_FALSE(fs::exists(dir_ / "panels.mp4.log"));
}

TEST_F(ReportTest, VideoWithoutFramesIsAnError) {
  try {
    write_video(dir_ / "none" / "%05d.png", dir_ / "panels.mp4", 20.0);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no video frames"), std::string::npos) << e.what();
  }
  fs::create_directories(dir_ / "empty");  // a folder without frames: ffmpeg's own error
  try {
    write_video(dir_ / "empty" / "%05d.png", dir_ / "panels.mp4", 20.0);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("ffmpeg failed"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir_ / "panels.mp4"));
  EXPECT_FALSE(fs::exists(dir_ / "panels.mp4.tmp"));
  EXPECT_THROW(write_video(dir_ / "%05d.png", dir_ / "v.mp4", 0.0), std::runtime_error);
}

}  // namespace
}  // namespace pgt::eval
