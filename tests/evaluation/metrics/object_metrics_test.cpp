#include "evaluation/metrics/object_metrics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace pgt::eval {
namespace {

constexpr double kKmh = 3.6;

ObjectFrame moving_frame(int index, double speed_mps, double orientation_deg) {
  ObjectFrame f;
  f.frame = index;
  f.visible = true;
  f.truth_speed_mps = speed_mps;
  f.truth_orientation_deg = orientation_deg;
  return f;
}

// 30 visible frames of a car driving away at 10 m/s (36 km/h, 90°). The grid has no estimate in
// frames 0-1, is 5 km/h fast in 2-4, right in speed but 10° off in 5-7, then 0.5 km/h fast and 1° off.
ObjectSeries converging_car() {
  ObjectSeries s;
  s.id = "car";
  for (int k = 0; k < 30; ++k) {
    ObjectFrame f = moving_frame(k, 10.0, 90.0);
    if (k >= 2 && k <= 4) f.grid_speed_mps = 10.0 + 5.0 / kKmh, f.grid_orientation_deg = 90.0;
    if (k >= 5 && k <= 7) f.grid_speed_mps = 10.0, f.grid_orientation_deg = 100.0;
    if (k >= 8) f.grid_speed_mps = 10.0 + 0.5 / kKmh, f.grid_orientation_deg = 91.0;
    s.frames.push_back(f);
  }
  return s;
}

TEST(ObjectSpeedFigures, ConvergenceWaitsForTheOrientationTheLagDoesNot) {
  const ObjectSpeedFigures f = object_speed_figures(converging_car(), 0.5);
  EXPECT_EQ(f.speed_lag_frames, 5);       // speed within 2 km/h from frame 5 on
  EXPECT_EQ(f.speed_converge_frames, 8);  // and within 5° only from frame 8
  // After the lag: frames 5-7 exact, 8-29 (22 frames) 0.5 km/h.
  EXPECT_NEAR(f.speed_mae_kmh, 22 * 0.5 / 25, 1e-9);
  // Every visible frame from the second: 1 x 36 km/h (no estimate: 0 km/h), 3 x 5, 3 x 0, 22 x 0.5.
  EXPECT_NEAR(f.speed_mae_all_kmh, (1 * 36.0 + 3 * 5.0 + 22 * 0.5) / 29, 1e-9);
  // Frames with an estimate (28): 3 x 0°, 3 x 10°, 22 x 1°.
  EXPECT_NEAR(f.orientation_motion_mae_deg, (3 * 10.0 + 22 * 1.0) / 28, 1e-9);
  EXPECT_TRUE(std::isnan(f.speed_mae_cuboid_kmh));  // no cuboid in any frame
}

TEST(ObjectSpeedFigures, FramesCountFromTheFirstVisibleFrameAndSkipHiddenOnes) {
  ObjectSeries s;
  // In range from frame 0, visible from frame 3, hidden in frames 6-7 (they neither break nor
  // count in the 10 frames), right from frame 4 on.
  for (int k = 0; k < 20; ++k) {
    ObjectFrame f = moving_frame(k, 5.0, 0.0);
    f.visible = k >= 3 && (k < 6 || k > 7);
    f.grid_speed_mps = k >= 4 ? 5.0 : 0.0;
    f.grid_orientation_deg = k >= 4 ? 359.0 : 180.0;  // 1° from 0°, across the wrap
    if (k == 6) f.grid_speed_mps = 50.0;              // hidden: ignored
    s.frames.push_back(f);
  }
  const ObjectSpeedFigures f = object_speed_figures(s, 0.5);
  EXPECT_EQ(f.speed_lag_frames, 1);       // frame 4 - frame 3
  EXPECT_EQ(f.speed_converge_frames, 1);
  EXPECT_NEAR(f.speed_mae_all_kmh, 0.0, 1e-9);  // from the second visible frame (4) on, all right
  EXPECT_NEAR(f.orientation_motion_mae_deg, (180.0 + 14 * 1.0) / 15, 1e-9);
}

TEST(ObjectSpeedFigures, StaticObjectsNeedNoOrientation) {
  ObjectSeries s;
  for (int k = 0; k < 12; ++k) {
    ObjectFrame f = moving_frame(k, 0.0, 45.0);  // standing, heading 45°
    f.grid_speed_mps = 0.2;                      // 0.72 km/h
    f.grid_orientation_deg = 270.0;              // meaningless at that speed
    s.frames.push_back(f);
  }
  const ObjectSpeedFigures f = object_speed_figures(s, 0.5);
  EXPECT_EQ(f.speed_converge_frames, 0);
  EXPECT_NEAR(f.speed_mae_all_kmh, 0.72, 1e-9);
  EXPECT_TRUE(std::isnan(f.orientation_motion_mae_deg));  // never moving
  EXPECT_TRUE(std::isnan(f.orientation_mae_converged_deg));
}

TEST(ObjectSpeedFigures, NeverSettledIsNaN) {
  ObjectSeries s;
  for (int k = 0; k < 15; ++k) {
    ObjectFrame f = moving_frame(k, 10.0, 90.0);
    f.grid_speed_mps = 10.0;
    f.grid_orientation_deg = k % 9 == 8 ? 120.0 : 90.0;  // 30° off in frame 8: runs of 8 and 6 frames
    s.frames.push_back(f);
  }
  const ObjectSpeedFigures f = object_speed_figures(s, 0.5);
  EXPECT_EQ(f.speed_lag_frames, 0);
  EXPECT_TRUE(std::isnan(f.speed_converge_frames));
  EXPECT_NEAR(f.orientation_motion_mae_deg, 30.0 / 15, 1e-9);
  EXPECT_TRUE(std::isnan(object_speed_figures(ObjectSeries{}, 0.5).speed_mae_all_kmh));
}

TEST(ObjectSpeedFigures, TheTrackEstimateIsReadTheSameWay) {
  // The converging car's figures with the estimates moved from the grid to the track.
  ObjectSeries s = converging_car();
  for (ObjectFrame& f : s.frames) {
    f.track_speed_mps = f.grid_speed_mps;
    f.track_orientation_deg = f.grid_orientation_deg;
    f.grid_speed_mps.reset();
    f.grid_orientation_deg.reset();
  }
  const ObjectSpeedFigures f = object_speed_figures(s, 0.5, Estimate::kTrack);
  EXPECT_EQ(f.speed_lag_frames, 5);
  EXPECT_EQ(f.speed_converge_frames, 8);
  EXPECT_NEAR(f.speed_mae_all_kmh, (1 * 36.0 + 3 * 5.0 + 22 * 0.5) / 29, 1e-9);
  EXPECT_NEAR(f.orientation_mae_converged_deg, 1.0, 1e-9);  // frames 8-29, 1 deg each
  EXPECT_TRUE(std::isnan(object_speed_figures(s, 0.5, Estimate::kGrid).speed_mae_kmh));
}

TEST(TrackContinuity, SwitchesAndFragmentsOverVisibleFrames) {
  ObjectSeries s;
  // Visible frames' matched tracks: 1 1 - - 1 2 2 (hidden: 9) - 2 3; frame 7 is hidden.
  const int ids[] = {1, 1, -1, -1, 1, 2, 2, 9, -1, 2, 3};
  for (int k = 0; k < 11; ++k) {
    ObjectFrame f = moving_frame(k, 5.0, 0.0);
    f.visible = k != 7;
    f.track_id = ids[k];
    s.frames.push_back(f);
  }
  const TrackContinuity c = track_continuity(s);
  EXPECT_EQ(c.id_switches, 2);  // 1 -> 2 at frame 5, 2 -> 3 at frame 10 (frame 7 is not visible)
  EXPECT_EQ(c.fragments, 2);    // resumed at frames 4 and 9
}

}  // namespace
}  // namespace pgt::eval
