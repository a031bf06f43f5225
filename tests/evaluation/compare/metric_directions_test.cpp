// The declared table of better directions: lookups by group and leaf, and every metric the bench
// writes has an entry.
#include "evaluation/compare/metric_directions.h"

#include <gtest/gtest.h>

#include <set>

namespace pgt::eval {
namespace {

std::optional<Better> better(const std::string& metric) {
  const auto d = direction_of(metric);
  return d ? std::optional<Better>(d->better) : std::nullopt;
}

TEST(MetricDirections, DeclaredDirections) {
  EXPECT_EQ(better("objects.leader.speed_mae_kmh"), Better::lower);
  EXPECT_EQ(better("objects.leader.speed_mae_all_kmh"), Better::lower);
  EXPECT_EQ(better("objects.leader.speed_lag_frames"), Better::lower);
  EXPECT_EQ(better("objects.leader.speed_converge_frames"), Better::lower);
  EXPECT_EQ(better("objects.leader.orientation_motion_std_deg"), Better::lower);
  EXPECT_EQ(better("objects.leader.orientation_motion_mae_deg"), Better::lower);
  EXPECT_EQ(better("objects.parked.static_label_fraction"), Better::higher);
  EXPECT_EQ(better("objects.leader.dynamic_label_fraction"), Better::higher);
  EXPECT_EQ(better("objects.leader.frames_visible"), Better::none);
  EXPECT_EQ(better("objects.leader.orientation_motion_mean_deg"), Better::none);
  EXPECT_EQ(better("objects.leader.orientation_geometry_mean_deg"), Better::none);
  EXPECT_EQ(better("objects.leader.orientation_truth_deg"), Better::none);
  EXPECT_EQ(better("grid.velocity_rmse_mps"), Better::lower);
  EXPECT_EQ(better("grid.dynamic_fpr"), Better::lower);
  EXPECT_EQ(better("grid.dynamic_tpr"), Better::higher);
  EXPECT_EQ(better("grid.occupancy_precision"), Better::higher);
  EXPECT_EQ(better("grid.occupancy_recall"), Better::higher);
  EXPECT_EQ(better("reconstruction.close_pairs_separated"), Better::higher);
  EXPECT_EQ(better("reconstruction.close_pair_frames"), Better::none);
  EXPECT_EQ(better("measurement.precision_0_10m"), Better::higher);
  EXPECT_EQ(better("measurement.recall_20_40m"), Better::higher);
  EXPECT_EQ(better("measurement.measured_cells_10_20m"), Better::none);
  EXPECT_EQ(better("timing_ms.total"), Better::lower);
  EXPECT_EQ(better("timing_ms.tracking"), Better::lower);
  EXPECT_EQ(better("particles.mean"), Better::none);
  EXPECT_EQ(better("frames"), Better::none);
  const auto nees = direction_of("grid.nees_mean");
  ASSERT_TRUE(nees);
  EXPECT_EQ(nees->better, Better::target);
  EXPECT_EQ(nees->target, 2.0);
}

TEST(MetricDirections, ObjectIdsMayHoldDots) {
  EXPECT_EQ(better("objects.flow.0.3.speed_mae_kmh"), Better::lower);
  EXPECT_EQ(better("objects.a.b.frames_visible"), Better::none);
}

TEST(MetricDirections, UndeclaredGetsNothing) {
  // The group must match as well as the leaf: nothing is guessed from a name.
  for (const char* m : {"foo.total", "total", "speed_mae_kmh", "objects.speed_mae_kmh", "grid.speed_mae_kmh",
                        "objects.leader.timing", "grid.new_metric", "measurement.precision_40_80m",
                        "timing_ms.total.x", "seed", ""})
    EXPECT_FALSE(direction_of(m)) << m;
}

TEST(MetricDirections, OneEntryEachWithADoc) {
  std::set<std::pair<std::string, std::string>> seen;
  for (const auto& d : metric_directions()) {
    EXPECT_TRUE(seen.insert({d.group, d.leaf}).second) << d.group << "." << d.leaf << " twice";
    EXPECT_FALSE(d.why.empty()) << d.group << "." << d.leaf;
    EXPECT_FALSE(d.leaf.empty());
  }
}

// Every key metrics.cpp (MetricsAccumulator::finish) and docs/outputs.md name: a metric dropped from the
// table would lose its verdict silently, so this list fails first.
TEST(MetricDirections, EveryBenchMetricIsDeclared) {
  std::vector<std::string> keys = {"frames",
                                   "grid.velocity_rmse_mps",
                                   "grid.nees_mean",
                                   "grid.dynamic_tpr",
                                   "grid.dynamic_fpr",
                                   "grid.occupancy_precision",
                                   "grid.occupancy_recall",
                                   "grid.occupancy_precision_visible",
                                   "grid.occupancy_recall_visible",
                                   "reconstruction.close_pair_frames",
                                   "reconstruction.close_pairs_separated",
                                   "reconstruction.close_pairs_separated_no_motion",
                                   "particles.mean",
                                   "particles.max"};
  for (const char* stage : {"sim", "render", "stereo", "measurement", "tracking", "reconstruction", "objects", "total"})
    keys.push_back(std::string("timing_ms.") + stage);
  for (const char* what : {"precision", "recall", "measured_cells", "reference_cells"})
    for (const char* band : {"0_10m", "10_20m", "20_40m"}) keys.push_back(std::string("measurement.") + what + "_" + band);
  for (const char* field :
       {"speed_lag_frames", "speed_mae_kmh", "speed_mae_cuboid_kmh", "speed_mae_all_kmh", "speed_converge_frames",
        "orientation_truth_deg", "orientation_motion_mean_deg", "orientation_motion_std_deg",
        "orientation_motion_mae_deg", "orientation_geometry_mean_deg", "orientation_geometry_std_deg",
        "frames_visible", "frames_associated", "static_label_fraction", "dynamic_label_fraction"})
    keys.push_back(std::string("objects.car_1.") + field);
  for (const char* field : {"speed_lag_frames", "speed_mae_kmh", "speed_mae_all_kmh", "speed_converge_frames",
                            "orientation_mae_deg", "id_switches", "fragments", "frames_tracked"})
    keys.push_back(std::string("objects.car.1.track.") + field);  // an id with a dot
  for (const char* field : {"mota", "motp_m", "idf1", "false_tracks_per_frame", "missed_fraction", "id_switches"})
    keys.push_back(std::string("tracks.") + field);
  for (const auto& k : keys) EXPECT_TRUE(direction_of(k)) << k;
  EXPECT_EQ(metric_directions().size(), keys.size());  // and nothing the bench does not write
}

}  // namespace
}  // namespace pgt::eval
