#include "evaluation/metrics/stereo_quality.h"

#include <cmath>

#include <gtest/gtest.h>

#include "tests/tracker/stereo/test_worlds.h"
#include "tracker/stereo/front_end.h"

namespace pgt::eval {
namespace {

grid::MeasurementGrid empty_grid() {
  grid::MeasurementGrid g;
  g.in_view.assign(g.occupied.size(), 1);
  return g;
}

void set(grid::MeasurementGrid& g, double x, double z) { g.occupied[*g.geometry.cell_of(x, z)] = 1; }

TEST(MeasurementQuality, CountsMatchesWithinTheStereoTolerance) {
  const stereo::StereoCamera camera;
  grid::MeasurementGrid reference = empty_grid(), measured = empty_grid();
  // Tolerance ±0.5 px of disparity: at 5 m σ_z = 25 · 0.5 / 180 m → ±1 cell; at 15 m
  // 0.625 m → ±6 rows.
  set(reference, 0.05, 5.05);
  set(measured, 0.15, 5.15);   // diagonal neighbour: matched
  set(measured, 0.05, 5.35);   // 3 rows away at 5 m: a false positive
  set(reference, 1.05, 15.05);
  set(measured, 1.05, 15.65);  // 6 rows away at 15 m: within tolerance
  set(reference, -1.05, 15.05);
  set(measured, -1.05, 15.85);  // 8 rows away: neither matches the other
  set(reference, -2.05, 25.05);  // 25 m: missed
  set(measured, -3.05, 25.05);   // 10 columns away: false
  const auto q = measurement_quality(measured, reference, camera);
  ASSERT_EQ(q.bands.size(), 3u);
  EXPECT_EQ(q.bands[0].measured_cells, 2);
  EXPECT_EQ(q.bands[0].measured_matched, 1);
  EXPECT_DOUBLE_EQ(q.bands[0].precision, 0.5);
  EXPECT_DOUBLE_EQ(q.bands[0].recall, 1.0);
  EXPECT_DOUBLE_EQ(q.bands[1].precision, 0.5);
  EXPECT_DOUBLE_EQ(q.bands[1].recall, 0.5);
  EXPECT_DOUBLE_EQ(q.bands[2].precision, 0.0);
  EXPECT_DOUBLE_EQ(q.bands[2].recall, 0.0);
  const auto metrics = quality_metrics(q);
  EXPECT_EQ(metrics[0].first, "precision_0_10m");
  EXPECT_EQ(metrics[5].first, "recall_10_20m");
}

TEST(MeasurementQuality, IgnoresCellsOutOfViewAndReportsUndefinedAsNaN) {
  const stereo::StereoCamera camera;
  grid::MeasurementGrid reference = empty_grid(), measured = empty_grid();
  set(measured, 0.05, 5.05);
  measured.in_view[*measured.geometry.cell_of(0.05, 5.05)] = 0;
  const auto q = measurement_quality(measured, reference, camera);
  EXPECT_EQ(q.bands[0].measured_cells, 0);
  EXPECT_TRUE(std::isnan(q.bands[0].precision));
  EXPECT_TRUE(std::isnan(q.bands[0].recall));
}

TEST(MeasurementQuality, RejectsDifferentGeometries) {
  grid::GridGeometry other;
  other.rows = 200;
  EXPECT_THROW(measurement_quality(grid::MeasurementGrid{}, grid::MeasurementGrid{other}, stereo::StereoCamera{}),
               std::invalid_argument);
}


// The analytic street frame through the stereo front end and through the ideal sensor.
const stereo::FrameResult& stereo_street() {
  static const stereo::FrameResult result = [] {
    stereo::StereoFrontEnd front_end(stereo::testing::default_camera(), stereo::StereoConfig{});
    return front_end.process_stereo(stereo::testing::street_frame().left, stereo::testing::street_frame().right);
  }();
  return result;
}

const stereo::FrameResult& ideal_street() {
  static const stereo::FrameResult result = [] {
    stereo::StereoConfig config;
    config.sensor = stereo::Sensor::kIdeal;
    stereo::StereoFrontEnd front_end(stereo::testing::default_camera(), config);
    return front_end.process(stereo::SensorImages{{}, {}, stereo::testing::street_frame().depth});
  }();
  return result;
}

TEST(MeasurementQuality, StereoMatchesTheIdealGridInPrecisionAndRecall) {
  const auto quality = measurement_quality(stereo_street().grid, ideal_street().grid, stereo::testing::default_camera());
  for (const auto& band : quality.bands) {
    RecordProperty("precision_" + std::to_string(int(band.band.z_min_m)), std::to_string(band.precision));
    RecordProperty("recall_" + std::to_string(int(band.band.z_min_m)), std::to_string(band.recall));
    std::printf("band %4.0f-%2.0f m: precision %.3f (%d/%d) recall %.3f (%d/%d)\n", band.band.z_min_m,
                band.band.z_max_m, band.precision, band.measured_matched, band.measured_cells, band.recall,
                band.reference_matched, band.reference_cells);
  }
  // The bar for 0–20 m.
  EXPECT_GE(quality.bands[0].precision, 0.9);
  EXPECT_GE(quality.bands[0].recall, 0.8);
  EXPECT_GE(quality.bands[1].precision, 0.9);
  EXPECT_GE(quality.bands[1].recall, 0.8);
}

}  // namespace
}  // namespace pgt::eval
