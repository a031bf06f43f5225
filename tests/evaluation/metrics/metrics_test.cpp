#include "evaluation/metrics/metrics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace pgt::eval {
namespace {

// A check of `metric` within [min, max], read from line `line`, judged by its median.
CheckSpec spec(const char* metric, std::optional<double> min, std::optional<double> max, int line) {
  CheckSpec c;
  c.metric = metric, c.min = min, c.max = max, c.line = line;
  return c;
}

TEST(ConvexOverlap, KnownAreas) {
  const std::vector<Eigen::Vector2d> unit = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  const std::vector<Eigen::Vector2d> shifted = {{0.5, 0}, {1.5, 0}, {1.5, 1}, {0.5, 1}};
  EXPECT_NEAR(convex_overlap_area(unit, shifted), 0.5, 1e-12);
  const std::vector<Eigen::Vector2d> far = {{5, 5}, {6, 5}, {6, 6}, {5, 6}};
  EXPECT_EQ(convex_overlap_area(unit, far), 0.0);
  // A diamond inscribed in the unit square: its whole area (0.5), whatever the orientation.
  std::vector<Eigen::Vector2d> diamond = {{0.5, 0}, {1, 0.5}, {0.5, 1}, {0, 0.5}};
  EXPECT_NEAR(convex_overlap_area(unit, diamond), 0.5, 1e-12);
  std::reverse(diamond.begin(), diamond.end());  // clockwise
  EXPECT_NEAR(convex_overlap_area(diamond, unit), 0.5, 1e-12);
}

// A fronto-parallel face 10 m ahead, pixels 300..340 x 200..300 of actor 7: its cells are the
// row at z = 10 m and the columns its pixels reproject to.
render::StereoFrame face_frame(int id, float depth_m) {
  render::StereoFrame f;
  f.width = 640;
  f.height = 480;
  f.left.assign(640 * 480, 0);
  f.right = f.left;
  f.depth.assign(640 * 480, std::numeric_limits<float>::infinity());
  f.ids.assign(640 * 480, 0);
  for (int v = 200; v <= 300; ++v)
    for (int u = 300; u <= 340; ++u) {
      f.depth[static_cast<std::size_t>(v * 640 + u)] = depth_m;
      f.ids[static_cast<std::size_t>(v * 640 + u)] = static_cast<std::uint32_t>(id);
    }
  return f;
}

TEST(TruthCells, FaceReprojectsToItsCells) {
  const stereo::StereoCamera camera;  // 640 x 480, f 600, cx 319.5
  const grid::GridGeometry g;
  const TruthCells t = truth_cells(face_frame(7, 10.05f), camera, g);
  // x = (u - 319.5) * 10.05 / 600: u 300 -> -0.327 m (column 60), u 340 -> 0.343 m (column 67).
  for (int col = 60; col <= 67; ++col) EXPECT_EQ(t.key[static_cast<std::size_t>(100 * g.cols + col)], 7) << col;
  EXPECT_EQ(t.key[static_cast<std::size_t>(100 * g.cols + 59)], 0);
  EXPECT_EQ(t.key[static_cast<std::size_t>(101 * g.cols + 64)], 0);
  EXPECT_EQ(t.cell_count.at(7), 8);
}

TEST(Checks, UnknownMetricsAreRejected) {
  EXPECT_NO_THROW(require_known_metrics({spec("objects.leader.speed_mae_kmh", std::nullopt, 1.0, 3),
                                         spec("grid.dynamic_tpr", 0.9, std::nullopt, 4),
                                         spec("measurement.precision_0_10m", 0.9, std::nullopt, 5)}));
  auto check = [](const char* metric) { return spec(metric, 0.9, std::nullopt, 0); };
  EXPECT_FALSE(validate(check("grid.dynamic_tpr")).has_value());
  EXPECT_EQ(validate(check("grid.dynamic_tp"))->text(), "checks: unknown metric 'grid.dynamic_tp'");
  EXPECT_THROW(require_known_metrics({spec("objects.leader.speed_mea_kmh", std::nullopt, 1.0, 3)}), ScenarioError);
  EXPECT_THROW(require_known_metrics({spec("grid.dynamic_tp", 0.9, std::nullopt, 3)}), ScenarioError);
  EXPECT_THROW(require_known_metrics({spec("speed", 0.9, std::nullopt, 3)}), ScenarioError);
  try {
    CheckSpec speed = check("speed");
    speed.line = 7;
    require_known_metrics({speed});
    ADD_FAILURE() << "an unknown metric passed";
  } catch (const ScenarioError& e) {
    EXPECT_STREQ(e.what(), "scenario.yaml:7: checks: unknown metric 'speed'");
  }
}

// Frame k of the car of face_frame (key 7, "leader"): 4 x 1.8 m at (0, 12), driving away at 10 m/s.
sim::Frame leader_frame(int k) {
  sim::Frame frame;
  frame.index = k;
  frame.time_s = 0.05 * k;
  sim::Actor actor;
  actor.id = "leader";
  actor.key = 7;
  actor.speed_mps = 10.0;
  actor.velocity_ego = {0.0, 10.0};
  actor.centre_ego = {0.0, 12.0};
  actor.heading_ego_rad = M_PI / 2;
  actor.length_m = 4.0;
  actor.width_m = 1.8;
  frame.actors.push_back(actor);
  return frame;
}

// Feeds an accumulator frames of face_frame(key)'s images, the ideal sensor's (empty) grid and no
// cuboids, with the truth and the cell estimates each test gives.
struct FaceFeed {
  render::StereoFrame images;
  stereo::FrameResult sensor;
  recon::ReconstructionResult none;
  std::vector<objects::Track> no_tracks;
  FaceFeed(const grid::GridGeometry& g, int key) : images(face_frame(key, 10.05f)) {
    sensor.sensor = stereo::Sensor::kIdeal;
    sensor.grid = grid::MeasurementGrid(g);
  }
  void add(MetricsAccumulator& metrics, const sim::Frame& frame, const grid::CellEstimates& e) const {
    metrics.add(FrameOutput{frame, images, sensor, e, none, none, no_tracks, {}, {}, {}, 0});
  }
};

// An actor driving away at 10 m/s whose cell estimate is 10 km/h off for five frames, then
// 0.5 km/h fast: lag 5 frames, MAE 0.5 km/h, grid velocity RMSE known, checks evaluated.
TEST(MetricsAccumulator, LagAndMaeOnAKnownSeries) {
  StageConfigs configs;
  configs.stereo.sensor = stereo::Sensor::kIdeal;
  MetricsAccumulator metrics(configs, "analytic");
  const grid::GridGeometry& g = configs.tracker.grid;
  const FaceFeed feed(g, 7);
  for (int k = 0; k < 30; ++k) {
    const sim::Frame frame = leader_frame(k);
    grid::CellEstimates e;
    e.resize(g);
    const double speed = 10.0 + (k < 5 ? 10.0 : 0.5) / 3.6;
    for (int col = 60; col <= 67; ++col) {
      const auto i = static_cast<std::size_t>(100 * g.cols + col);
      e.occupancy[i] = 1.0f;
      e.has_velocity[i] = 1;
      e.vz[i] = static_cast<float>(speed);
      e.var_vx[i] = e.var_vz[i] = 0.25f;
      e.dynamic[i] = 1;
    }
    feed.add(metrics, frame, e);
  }
  const RunRecord r = metrics.finish({spec("objects.leader.speed_mae_kmh", std::nullopt, 1.0, 1),
                                      spec("objects.leader.speed_lag_frames", std::nullopt, 4.0, 2)});
  EXPECT_EQ(r.metrics.at("objects.leader.frames_visible"), 30);
  EXPECT_EQ(r.metrics.at("objects.leader.speed_lag_frames"), 5);
  EXPECT_NEAR(r.metrics.at("objects.leader.speed_mae_kmh"), 0.5, 1e-4);
  EXPECT_EQ(r.metrics.at("grid.dynamic_tpr"), 1.0);
  const double rmse = std::sqrt((5 * std::pow(10.0 / 3.6, 2) + 25 * std::pow(0.5 / 3.6, 2)) / 30);
  EXPECT_NEAR(r.metrics.at("grid.velocity_rmse_mps"), rmse, 1e-4);
  ASSERT_EQ(r.checks.size(), 2u);
  EXPECT_TRUE(r.checks[0].pass);
  EXPECT_FALSE(r.checks[1].pass);  // lag 5 > 4
  EXPECT_THROW(metrics.finish({spec("objects.nobody.speed_mae_kmh", std::nullopt, 1.0, 1)}), ScenarioError);
}

// evaluation.object_speed on a closed form: the car of face_frame drives away at 10 m/s; four of its
// cells say (0, 10) m/s with variance 0.04 (m/s)^2 per axis, four say (0, 4) m/s but with 25 (m/s)^2
// along z (cells that do not constrain the speed along the motion, as a car's side). The mean gives
// 7 m/s; the information weighting (variance + 0.01 per axis) gives (20 * 10 + 4 / 25.01) /
// (20 + 1 / 25.01) m/s.
double object_speed_error_kmh(ObjectSpeed how) {
  StageConfigs configs;
  configs.stereo.sensor = stereo::Sensor::kIdeal;
  configs.evaluation.object_speed = how;
  MetricsAccumulator metrics(configs, "analytic");
  const grid::GridGeometry& g = configs.tracker.grid;
  const FaceFeed feed(g, 7);
  for (int k = 0; k < 20; ++k) {
    const sim::Frame frame = leader_frame(k);
    grid::CellEstimates e;
    e.resize(g);
    for (int col = 60; col <= 67; ++col) {
      const auto i = static_cast<std::size_t>(100 * g.cols + col);
      const bool constraining = col < 64;
      e.occupancy[i] = 1.0f;
      e.has_velocity[i] = 1;
      e.vz[i] = constraining ? 10.0f : 4.0f;
      e.var_vx[i] = 0.04f;
      e.var_vz[i] = constraining ? 0.04f : 25.0f;
      e.dynamic[i] = 1;
    }
    feed.add(metrics, frame, e);
  }
  const RunRecord r = metrics.finish({});
  EXPECT_EQ(r.metrics.at("objects.leader.frames_visible"), 20);
  return r.metrics.at("objects.leader.speed_mae_all_kmh");
}

TEST(MetricsAccumulator, ObjectSpeedMeanOrInformationWeighted) {
  EXPECT_NEAR(object_speed_error_kmh(ObjectSpeed::kMean), 3.0 * 3.6, 1e-4);
  const double w_fast = 1.0 / (0.04 + 0.01), w_slow = 1.0 / (25.0 + 0.01);
  const double vz = (w_fast * 10.0 + w_slow * 4.0) / (w_fast + w_slow);
  EXPECT_NEAR(object_speed_error_kmh(ObjectSpeed::kInformation), (10.0 - vz) * 3.6, 1e-3);
}

// The car of face_frame: its visible face is the 8 cells of row 100 (z 10.05 m), its true box
// (0, 12), 4 x 1.8 m driving away, holds x -0.85..0.85 (18 columns) by z 10.05..13.95 (40 rows).
// A tracker that fills the body is right by the footprint truth and wrong by the visible one; one
// that marks only the face, the reverse.
TEST(MetricsAccumulator, FootprintAndVisibleOccupancyTruth) {
  auto run = [](bool whole_body) {
    StageConfigs configs;
    configs.stereo.sensor = stereo::Sensor::kIdeal;
    configs.evaluation.measurement_every = 0;
    MetricsAccumulator metrics(configs, "footprint");
    const grid::GridGeometry& g = configs.tracker.grid;
    const FaceFeed feed(g, 7);
    sim::Frame frame;
    sim::Actor actor;
    actor.id = "car";
    actor.key = 7;
    actor.centre_ego = {0.0, 12.0};
    actor.heading_ego_rad = M_PI / 2;
    actor.length_m = 4.0;
    actor.width_m = 1.8;
    frame.actors.push_back(actor);
    grid::CellEstimates e;
    e.resize(g);
    for (int row = 100; row < (whole_body ? 140 : 101); ++row)
      for (int col = whole_body ? 55 : 60; col <= (whole_body ? 72 : 67); ++col)
        e.occupancy[static_cast<std::size_t>(row * g.cols + col)] = 1.0f;
    feed.add(metrics, frame, e);
    return metrics.finish({}).metrics;
  };
  const auto face = run(false), body = run(true);
  EXPECT_EQ(face.at("grid.occupancy_precision_visible"), 1.0);
  EXPECT_EQ(face.at("grid.occupancy_recall_visible"), 1.0);
  EXPECT_EQ(face.at("grid.occupancy_precision"), 1.0);
  EXPECT_DOUBLE_EQ(face.at("grid.occupancy_recall"), 8.0 / 720.0);
  EXPECT_DOUBLE_EQ(body.at("grid.occupancy_precision_visible"), 8.0 / 720.0);
  EXPECT_EQ(body.at("grid.occupancy_recall_visible"), 1.0);
  EXPECT_EQ(body.at("grid.occupancy_precision"), 1.0);
  EXPECT_EQ(body.at("grid.occupancy_recall"), 1.0);
}


// A building (scenery key 9) fills the face of face_frame: its cells are static truth, so
// grid.dynamic_fpr is measured on them (a tracker that calls 2 of its 8 cells dynamic: 0.25) and
// velocities are judged against zero; it is no object of its own. Without the key in the frame's
// scenery list the same pixels are nobody's and nothing is measured.
TEST(MetricsAccumulator, SceneryIsStaticTruth) {
  auto run = [](bool scenery) {
    StageConfigs configs;
    configs.stereo.sensor = stereo::Sensor::kIdeal;
    configs.evaluation.measurement_every = 0;
    MetricsAccumulator metrics(configs, "scenery");
    const grid::GridGeometry& g = configs.tracker.grid;
    const FaceFeed feed(g, 9);
    sim::Frame frame;
    if (scenery) frame.scenery_keys = {9};
    grid::CellEstimates e;
    e.resize(g);
    for (int col = 60; col <= 67; ++col) {
      const auto i = static_cast<std::size_t>(100 * g.cols + col);
      e.occupancy[i] = 1.0f;
      e.has_velocity[i] = 1;
      e.vx[i] = 0.3f;
      e.var_vx[i] = e.var_vz[i] = 0.25f;
      e.dynamic[i] = col < 62;
    }
    feed.add(metrics, frame, e);
    return metrics.finish({});
  };
  const RunRecord with = run(true), without = run(false);
  EXPECT_DOUBLE_EQ(with.metrics.at("grid.dynamic_fpr"), 0.25);
  EXPECT_NEAR(with.metrics.at("grid.velocity_rmse_mps"), 0.3, 1e-6);
  EXPECT_EQ(with.metrics.at("grid.occupancy_recall_visible"), 1.0);
  EXPECT_TRUE(with.objects.empty());
  EXPECT_TRUE(std::isnan(without.metrics.at("grid.dynamic_fpr")));
}

}  // namespace
}  // namespace pgt::eval
