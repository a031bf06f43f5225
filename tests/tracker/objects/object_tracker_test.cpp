#include "tracker/objects/object_tracker.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <set>

#include <gtest/gtest.h>

#include "tests/tracker/objects/box_world.h"

namespace pgt::objects {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDt = 0.05;

// The reported track nearest to p, or nullptr.
const Track* track_near(const std::vector<Track>& tracks, const Eigen::Vector2d& p, double within_m) {
  const Track* best = nullptr;
  for (const Track& t : tracks)
    if (t.reported() && (t.position() - p).norm() < within_m && (!best || (t.position() - p).norm() < (best->position() - p).norm()))
      best = &t;
  return best;
}

// The mean of |v| over the tracked frames whose track is at least `min_age` frames old.
double mean_abs(const std::vector<double>& v, const std::vector<int>& age, int min_age) {
  double sum = 0;
  int n = 0;
  for (std::size_t k = 0; k < v.size(); ++k)
    if (age[k] >= min_age) sum += std::abs(v[k]), ++n;
  return n > 0 ? sum / n : 0.0;
}

// A car crossing the view at `heading_deg` and `speed_mps` through (x0, z0) at frame 20, standing
// ego, perfect sensor with the default view. Returns the speed error (m/s) and heading error (deg)
// of the track on each frame the car is tracked, with the track's age (frames since its first
// view), and the number of distinct track ids.
struct CrossingResult {
  std::vector<double> speed_error, heading_error_deg;
  std::vector<int> age;
  std::set<int> ids;
  int frames_tracked = 0;
};
CrossingResult cross(double heading_deg, double speed_mps, Eigen::Vector2d through, int frames) {
  ObjectConfig config;
  config.disparity_sigma_px = config.face_disparity_sigma_px = config.edge_sigma_px = 0.25;  // a perfect sensor: the filter is told of little noise
  const SensorView view;
  ObjectTracker tracker(config, view);
  const Eigen::Vector2d dir(std::cos(heading_deg * kPi / 180), std::sin(heading_deg * kPi / 180));
  CrossingResult r;
  for (int k = 0; k < frames; ++k) {
    test::BoxWorld car{through + dir * speed_mps * kDt * (k - 20), heading_deg * kPi / 180};
    const auto points = car.visible_points(view, 0.03);
    std::vector<Cluster> clusters;
    if (points.size() > 10) clusters.push_back(bin_points(points, config.cell_m));
    const auto& tracks = tracker.step(clusters, grid::Odometry{0.0, 0.0, kDt});
    if (const Track* t = track_near(tracks, car.centre, 3.0)) {
      ++r.frames_tracked;
      r.ids.insert(t->id);
      r.speed_error.push_back(t->speed_mps() - speed_mps);
      r.age.push_back(t->age);
      double d = std::fmod(std::abs(t->orientation_deg(0.5) - heading_deg), 360.0);
      r.heading_error_deg.push_back(std::min(d, 360.0 - d));
    }
  }
  return r;
}

TEST(ObjectTracker, ACrossingCarIsOneTrackWithItsSpeedWithinAFewFrames) {
  // 40 km/h at the paper's 135 deg, 15 m ahead: entering from the right edge of the view.
  const double v = 40 / 3.6;
  const CrossingResult r = cross(135.0, v, {0.0, 15.0}, 40);
  EXPECT_EQ(r.ids.size(), 1u);
  ASSERT_GT(r.frames_tracked, 25);
  // From 10 frames (0.5 s) after its first view on, within 1 km/h and 1 deg, 0.3 km/h on average:
  // the growing view does not move the track. (What is left is the lattice: an end moves by whole
  // cells' means.)
  EXPECT_LT(mean_abs(r.speed_error, r.age, 10) * 3.6, 0.3);
  for (std::size_t k = 0; k < r.speed_error.size(); ++k) {
    if (r.age[k] < 10) continue;
    EXPECT_LT(std::abs(r.speed_error[k]) * 3.6, 1.0) << "age " << r.age[k];
    EXPECT_LT(r.heading_error_deg[k], 1.0) << "age " << r.age[k];
  }
}

// A car driving away at 5 m/s straight ahead, seen at its rear face only, with a few stray points in
// front of that face from frame 8 that creep 0.05 m a frame towards the camera for four frames and
// then hold (SGBM's, on follow_leader's leader: 6-14 of 4,900 points up to 0.2 m in front). Returns
// the mean |speed error| (m/s) over frames 8-20.
double stray_points_speed_error(int face_end_rank_points) {
  ObjectConfig config;
  config.disparity_sigma_px = config.face_disparity_sigma_px = config.edge_sigma_px = 0.25;
  config.face_end_rank_points = face_end_rank_points;
  const SensorView view;
  ObjectTracker tracker(config, view);
  const double v = 5.0;
  double sum = 0;
  int n = 0;
  for (int k = 0; k <= 20; ++k) {
    const test::BoxWorld car{{0.0, 14.0 + v * kDt * k}, kPi / 2};
    auto points = car.visible_points(view, 0.03);
    const double rear = car.centre.y() - 0.5 * car.length_m;
    if (k >= 8)
      for (int j = 0; j < 8; ++j) points.emplace_back(-0.35 + 0.1 * j, rear - 0.05 * std::min(k - 8, 4));
    const auto& tracks = tracker.step({bin_points(points, config.cell_m)}, grid::Odometry{0.0, 0.0, kDt});
    const Track* t = track_near(tracks, car.centre, 3.0);
    if (k >= 8) {
      EXPECT_NE(t, nullptr) << "frame " << k;
      if (t) sum += std::abs(t->speed_mps() - v), ++n;
    }
  }
  return n > 0 ? sum / n : 1e9;
}

TEST(ObjectTracker, AFaceEndSkipsTheFewStrayPointsInFrontOfTheFace) {
  // Measured: 0.008 m/s with the ranked end, 0.31 with the outermost supported cell.
  const double ranked = stray_points_speed_error(25), outermost = stray_points_speed_error(0);
  EXPECT_LT(ranked, 0.05) << "m/s";
  EXPECT_GT(outermost, 0.2) << "the outermost supported cell follows the strays";
}

TEST(ObjectTracker, ASecondViewOfTheSameEndGivesTheSpeed) {
  // A car entering the view, its first view showing one end of its length: that end is measured to
  // the stereo noise, the centre lies an unknown extent behind it. Its second view moves the end by
  // the car's motion, which is the velocity's to take, not the extent's: so the track's speed on its
  // second frame is the car's, within the prior's pull (a new track's speed is 0 with
  // init_speed_sigma_mps). Were centre and extent independent at birth, half the motion would go to
  // the extent (24 km/h on the 40 km/h car).
  for (const double heading : {135.0, 45.0, 0.0}) {
    const double v = 40 / 3.6;
    const CrossingResult r = cross(heading, v, {0.0, 15.0}, 30);
    ASSERT_FALSE(r.age.empty()) << heading;
    std::size_t second = 0;
    while (second < r.age.size() && r.age[second] < 1) ++second;
    ASSERT_LT(second, r.age.size()) << heading;
    EXPECT_EQ(r.age[second], 1) << heading;
    EXPECT_LT(std::abs(r.speed_error[second]) * 3.6, 4.0) << heading << " deg: " << (v + r.speed_error[second]) * 3.6 << " km/h";
  }
}

TEST(ObjectTracker, EveryHeadingAtRoadSpeeds) {
  for (const double heading : {0.0, 45.0, 180.0, 225.0}) {
    for (const double kmh : {20.0, 60.0}) {
      const CrossingResult r = cross(heading, kmh / 3.6, {0.0, 15.0}, 36);
      EXPECT_EQ(r.ids.size(), 1u) << heading << " deg " << kmh << " km/h";
      ASSERT_GT(r.speed_error.size(), 12u) << heading << " deg " << kmh << " km/h";
      EXPECT_LT(mean_abs(r.speed_error, r.age, 12) * 3.6, 0.5) << heading << " deg " << kmh << " km/h";
      for (std::size_t k = 0; k < r.speed_error.size(); ++k) {
        if (r.age[k] >= 12) {
          EXPECT_LT(std::abs(r.speed_error[k]) * 3.6, 1.0) << heading << " deg " << kmh << " km/h, age " << r.age[k];
        }
      }
    }
  }
}

// The mean speed error (m/s) of the track on a car 15 m ahead of a standing ego, driving away
// along z at 8 m/s and accelerating at `accel_mps2` from frame 20, over frames 30-79.
double ramp_error(MotionModel motion, double accel_mps2) {
  ObjectConfig config;
  config.motion = motion;
  config.disparity_sigma_px = config.face_disparity_sigma_px = config.edge_sigma_px = 0.25;  // a perfect sensor
  const SensorView view;
  ObjectTracker tracker(config, view);
  double sum = 0;
  int n = 0;
  for (int k = 0; k < 80; ++k) {
    const double t = k * kDt, t0 = 20 * kDt, ramp = std::max(0.0, t - t0);
    const double z = 15.0 + 8.0 * t + 0.5 * accel_mps2 * ramp * ramp, speed = 8.0 + accel_mps2 * ramp;
    test::BoxWorld car{{0.0, z}, kPi / 2};
    std::vector<Cluster> clusters{bin_points(car.visible_points(view, 0.03), config.cell_m)};
    const auto& tracks = tracker.step(clusters, grid::Odometry{0.0, 0.0, kDt});
    const Track* track = track_near(tracks, car.centre, 3.0);
    if (k >= 30 && track) sum += std::abs(track->speed_mps() - speed), ++n;
  }
  EXPECT_EQ(n, 50);
  return n > 0 ? sum / n : 1e9;
}

TEST(ObjectTracker, TheImmOfConstantVelocityAndAccelerationFollowsARamp) {
  // A car accelerating at 1.5 m/s^2 (the follow_leader scenario's ramps): constant velocity lags
  // it, the IMM with a constant-acceleration model does not, at half the error or better ...
  const double cv = ramp_error(MotionModel::kConstantVelocity, 1.5);
  const double imm = ramp_error(MotionModel::kInteractingVelocityAcceleration, 1.5);
  EXPECT_LT(imm, 0.5 * cv) << "cv " << cv << " m/s, imm_cv_ca " << imm << " m/s";
  // ... and at constant speed it is as steady as constant velocity alone, within 0.1 km/h.
  EXPECT_LT(ramp_error(MotionModel::kInteractingVelocityAcceleration, 0.0) * 3.6, 0.1);
}

// A leader 15 m ahead of an ego that follows it at a constant gap: both drive at 8 m/s and
// accelerate at 1.5 m/s^2 from frame 20 (follow_leader's ramps), at the default stereo noise. In the
// ego frame the leader's rear face stands still, so its disparity holds, and a whole-pixel lock of it
// (SGBM's) would be a constant offset, none of the speed. Returns the mean |speed error| (m/s) over
// frames 30-79, with objects.face_lock_rate_px at `lock_rate_px` (0: off).
double constant_gap_error(double lock_rate_px) {
  ObjectConfig config;
  config.face_lock_rate_px = lock_rate_px;
  const SensorView view;
  ObjectTracker tracker(config, view);
  auto ego_s = [](double t) { const double r = std::max(0.0, t - 20 * kDt); return 8.0 * t + 0.75 * r * r; };
  double sum = 0;
  int n = 0;
  for (int k = 0; k < 80; ++k) {
    const double t = k * kDt, speed = 8.0 + 1.5 * std::max(0.0, t - 20 * kDt);
    const double moved = k > 0 ? ego_s(t) - ego_s(t - kDt) : 8.0 * kDt;  // exact: the ego's displacement this frame
    test::BoxWorld car{{0.0, 15.0}, kPi / 2};
    std::vector<Cluster> clusters{bin_points(car.visible_points(view, 0.03), config.cell_m)};
    const auto& tracks = tracker.step(clusters, grid::Odometry{moved / kDt, 0.0, kDt});
    const Track* track = track_near(tracks, car.centre, 3.0);
    if (k >= 30 && track) sum += std::abs(track->speed_mps() - speed), ++n;
  }
  EXPECT_EQ(n, 50);
  return n > 0 ? sum / n : 1e9;
}

TEST(ObjectTracker, AFaceWhoseDisparityHoldsIsMeasuredAtItsSteadyNoise) {
  // Told the face's full 1 px noise (0.9 m of depth at the face's 12.75 m), the track's gain on
  // the face is low and it lags the ramp; at the steady 0.1 px it follows. Measured: 0.65 m/s off,
  // 0.21 on.
  const double off = constant_gap_error(0.0), on = constant_gap_error(ObjectConfig{}.face_lock_rate_px);
  EXPECT_LT(on, 0.5 * off) << "off " << off << " m/s, on " << on << " m/s";
}

// A car approaching a standing ego at `speed_mps` from 26 m, its front face towards the
// camera, every point's disparity locked to the nearest whole pixel (SGBM's lock at its worst: the
// face's depth jumps by z^2 / (b f), 2.5 m at 21 m, 0.4 m at 8.5 m). Returns the mean |speed error|
// (m/s) over the frames the face is nearer than 20 m, with objects.face_lock_rate_px at
// `lock_rate_px`.
double locked_approach_error(double lock_rate_px, double speed_mps) {
  ObjectConfig config;
  config.face_lock_rate_px = lock_rate_px;
  const SensorView view;
  const double fb = view.focal_px * view.baseline_m;
  ObjectTracker tracker(config, view);
  double sum = 0;
  int n = 0;
  for (int k = 0; 26.0 - speed_mps * kDt * k > 8.0; ++k) {
    test::BoxWorld car{{0.0, 26.0 - speed_mps * kDt * k}, -kPi / 2};
    std::vector<Eigen::Vector2d> points = car.visible_points(view, 0.03);
    for (Eigen::Vector2d& p : points) p *= fb / std::round(fb / p.y()) / p.y();  // along its ray, to the whole disparity
    const auto& tracks = tracker.step({bin_points(points, config.cell_m)}, grid::Odometry{0.0, 0.0, kDt});
    const Track* track = track_near(tracks, car.centre, 4.0);
    if (car.centre.y() < 22.25 && track) sum += std::abs(track->speed_mps() - speed_mps), ++n;
  }
  EXPECT_GT(n, 10);
  return n > 0 ? sum / n : 1e9;
}

TEST(ObjectTracker, AFaceWhoseDisparityMovesIsNotBelievedSteady) {
  // Approaching at 8 m/s the face's disparity moves 0.18 px a frame at 20 m, more nearer: above the
  // lock rate, so the face keeps its full noise and the whole-pixel jumps are averaged as noise, as
  // with the model off. Believed steady throughout (a lock rate no motion reaches), the track would
  // follow the jumps. Measured: 0.445 m/s off, 0.446 on, 1.25 believed steady.
  const double v = 8.0;
  const double off = locked_approach_error(0.0, v), on = locked_approach_error(ObjectConfig{}.face_lock_rate_px, v);
  const double believed = locked_approach_error(10.0, v);
  EXPECT_LT(on, 1.15 * off + 0.05) << "off " << off << " m/s, on " << on << " m/s";
  EXPECT_GT(believed, 1.5 * on) << "on " << on << " m/s, believed steady " << believed << " m/s";
}

// The same cluster, every point at `height_m` above the road: a 1.5 x 0.4 m patch 18 m ahead and
// 8 m right, fixed in the image (the ego drives at 3 m/s, so over the ground it moves with the
// ego, as the sidewalk clutter of urban_mixed does). Returns the reported tracks after 20 frames.
int reported_tracks_of_a_patch(double height_m, double min_top_m) {
  ObjectConfig config;
  config.min_top_m = min_top_m;
  const SensorView view;
  ObjectTracker tracker(config, view);
  const test::BoxWorld patch{{8.0, 18.0}, 0.0, 1.5, 0.4};
  std::size_t reported = 0;
  for (int k = 0; k < 20; ++k) {
    const auto points = patch.visible_points(view, 0.03);
    const std::vector<double> heights(points.size(), height_m);
    const auto& tracks = tracker.step({bin_points(points, config.cell_m, heights)}, grid::Odometry{3.0, 0.0, kDt});
    reported = static_cast<std::size_t>(std::count_if(tracks.begin(), tracks.end(), [](const Track& t) { return t.reported(); }));
  }
  return static_cast<int>(reported);
}

TEST(ObjectTracker, AClusterLowerThanARoadUserStartsNoTrack) {
  EXPECT_EQ(reported_tracks_of_a_patch(0.3, ObjectConfig{}.min_top_m), 0);  // a kerb's height
  EXPECT_EQ(reported_tracks_of_a_patch(1.0, ObjectConfig{}.min_top_m), 1);  // a walker's
  EXPECT_EQ(reported_tracks_of_a_patch(0.3, 0.0), 1);                       // the test off
}

TEST(ObjectTracker, ALowClusterStillMeasuresAnEstablishedTrack) {
  // A car drives away at 8 m/s; in frames 20-24 the cluster of it holds only its points below
  // 0.5 m (as when the reconstruction cuts its body off). The height test holds back new tracks
  // only: the car's track is measured in those frames as in every other, and it stays one track.
  ObjectConfig config;
  const SensorView view;
  ObjectTracker tracker(config, view);
  std::set<int> ids;
  for (int k = 0; k < 40; ++k) {
    const test::BoxWorld car{{2.0, 12.0 + 8.0 * kDt * k}, kPi / 2};
    const auto points = car.visible_points(view, 0.03);
    const bool low = k >= 20 && k < 25;
    const auto& tracks = tracker.step({bin_points(points, config.cell_m, std::vector<double>(points.size(), low ? 0.3 : 1.4))},
                                      grid::Odometry{0.0, 0.0, kDt});
    const Track* t = track_near(tracks, car.centre, 2.0);
    if (k < 5) continue;
    ASSERT_NE(t, nullptr) << "frame " << k;
    ids.insert(t->id);
    if (low) {
      EXPECT_EQ(t->status, TrackStatus::kConfirmed) << "frame " << k;
    }
  }
  EXPECT_EQ(ids.size(), 1u);
}

TEST(ObjectTracker, ACarPassingAPostJoinedToItInOneClusterKeepsItsBox) {
  // A car drives away along z at 8 m/s, 2 m right of the camera; a 0.5 m post stands 0.8 m beside
  // its left side, and while the car passes it the reconstruction gives one cluster of both. The
  // car's track is established (its heading known): the cells beyond its predicted box are the
  // post's, not the car's, so its width stays 1.8 m and its velocity along z.
  ObjectConfig config;
  const SensorView view;
  ObjectTracker tracker(config, view);
  const double post_z = 24.0;
  const test::BoxWorld post{{2.0 - 0.9 - 0.8 - 0.25, post_z}, 0.0, 0.5, 0.5};
  int merged = 0;
  for (int k = 0; k < 60; ++k) {
    const test::BoxWorld car{{2.0, 12.0 + 8.0 * kDt * k}, kPi / 2};
    std::vector<Eigen::Vector2d> points = car.visible_points(view, 0.03);
    std::vector<Cluster> clusters;
    const bool beside = std::abs(car.centre.y() - post_z) < 2.25 + 0.25;
    if (beside) {
      const auto more = post.visible_points(view, 0.03);
      points.insert(points.end(), more.begin(), more.end());
      ++merged;
    } else {
      clusters.push_back(bin_points(post.visible_points(view, 0.03), config.cell_m));
    }
    clusters.push_back(bin_points(points, config.cell_m));
    const auto& tracks = tracker.step(clusters, grid::Odometry{0.0, 0.0, kDt});
    if (k < 20) continue;  // established
    const Track* t = track_near(tracks, car.centre, 2.0);
    ASSERT_NE(t, nullptr) << "frame " << k;
    EXPECT_NEAR(t->position().x(), 2.0, 0.15) << "frame " << k << (beside ? ", beside the post" : "");
    EXPECT_NEAR(t->velocity().x(), 0.0, 0.3) << "frame " << k << (beside ? ", beside the post" : "");
    EXPECT_NEAR(t->velocity().y(), 8.0, 0.3) << "frame " << k << (beside ? ", beside the post" : "");
    EXPECT_LT(std::min(t->extent[0], t->extent[1]), 2.0) << "frame " << k << (beside ? ", beside the post" : "");
  }
  EXPECT_GT(merged, 8);
}

// A car ahead on the ego's road, seen at the default 1 px depth noise: it stands (nearly) still in
// the ego frame, and only the compensation of the ego's own motion tells its ground speed. The
// forward speeds of the track near it from its second view on (its first has no velocity; NaN where
// none is near), with the velocity's prior spread along the ego's axis by `ego_factor`
// (objects.init_speed_ego_factor).
std::vector<double> forward_speeds_ahead(bool modes, double ego_factor, double ego_mps, double car_mps, double z0_m, int views) {
  const SensorView view;
  ObjectConfig config;
  config.birth_modes = modes;
  config.init_speed_ego_factor = ego_factor;
  ObjectTracker tracker(config, view);
  std::vector<double> speeds;
  for (int k = 0; k < views; ++k) {
    test::BoxWorld car{{0.0, z0_m + (car_mps - ego_mps) * kDt * k}, kPi / 2};
    std::vector<Cluster> clusters{bin_points(car.visible_points(view, 0.03), config.cell_m)};
    const auto& tracks = tracker.step(clusters, grid::Odometry{ego_mps, 0.0, kDt});
    if (k == 0) continue;
    // Near the car: its centre starts at the rear face seen, half a car short of the car's centre.
    const Track* t = track_near(tracks, car.centre, 5.0);
    speeds.push_back(t ? t->velocity().y() : std::numeric_limits<double>::quiet_NaN());
  }
  return speeds;
}

// A car 20 m ahead driving with the ego at 25 m/s (motorway traffic; 1 px is 2.2 m of depth there).
// With birth_modes the track is within 1 m/s of it from its fourth view on (the modes weighed by
// three views); the broad prior alone (0 with sigma 20 m/s on both axes) is still more than 1 m/s
// slow at its eighth. With a standing ego the modes are not used: the tracks are the broad prior's,
// bit for bit.
TEST(ObjectTracker, BirthModesGiveTrafficDrivingWithTheEgoItsSpeedWithinFourViews) {
  const auto with = forward_speeds_ahead(true, 0.0, 25.0, 25.0, 20.0, 8);
  const auto without = forward_speeds_ahead(false, 0.0, 25.0, 25.0, 20.0, 8);
  for (std::size_t k = 2; k < with.size(); ++k) {  // views 4 to 8
    EXPECT_NEAR(with[k], 25.0, 1.0) << "view " << k + 2;
    EXPECT_LT(without[k], 24.0) << "view " << k + 2;
  }
  // Standing ego: the same tracks with and without.
  EXPECT_EQ(forward_speeds_ahead(true, 0.0, 0.0, 10.0, 20.0, 8), forward_speeds_ahead(false, 0.0, 0.0, 10.0, 20.0, 8));
}

// A fast ego (40 m/s) closes on a car 36 m ahead at 34 m/s (1 px is 7 m of depth there). With the
// prior spread along the ego's axis (the default, twice the ego's speed) the track is within 1 m/s
// of the car's speed from its eighth view on; at rest with sigma 20 m/s alone it is still more than
// 5 m/s slow at its twelfth (its box lagging 4 m behind the car's face: on SUMO's game/highway such
// tracks lost their car and were started again, 11 in 55 frames). A standing ego's tracks do not
// see the spread.
TEST(ObjectTracker, AVelocityPriorSpreadAlongTheEgosAxisFollowsMotorwayTraffic) {
  const double factor = ObjectConfig{}.init_speed_ego_factor;
  ASSERT_EQ(factor, 2.0);
  const auto spread = forward_speeds_ahead(false, factor, 40.0, 34.0, 36.0, 12);
  const auto at_rest = forward_speeds_ahead(false, 0.0, 40.0, 34.0, 36.0, 12);
  for (std::size_t k = 6; k < spread.size(); ++k) EXPECT_NEAR(spread[k], 34.0, 1.0) << "view " << k + 2;
  EXPECT_LT(at_rest.back(), 29.0);
  EXPECT_EQ(forward_speeds_ahead(false, factor, 0.0, 10.0, 20.0, 8), forward_speeds_ahead(false, 0.0, 0.0, 10.0, 20.0, 8));
}

TEST(ObjectTracker, VelocityHintsAreTheBoxAndVelocityOfMeasuredMovingTracks) {
  // The feedback to the grid: a crossing car's track gives its box and velocity; a parked car's
  // track gives none, nor does a track in its first frame (tentative, no velocity yet).
  ObjectConfig config;
  const SensorView view;
  ObjectTracker tracker(config, view);
  const double v = 30 / 3.6, heading = 135 * kPi / 180;
  const Eigen::Vector2d dir(std::cos(heading), std::sin(heading));
  EXPECT_TRUE(tracker.velocity_hints().empty());
  for (int k = 0; k < 30; ++k) {
    test::BoxWorld car{Eigen::Vector2d(2.0, 14.0) + dir * v * kDt * k, heading};
    test::BoxWorld parked{{-3.5, 20.0}, kPi / 2};
    std::vector<Cluster> clusters{bin_points(car.visible_points(view, 0.03), config.cell_m),
                                  bin_points(parked.visible_points(view, 0.03), config.cell_m)};
    tracker.step(clusters, grid::Odometry{0.0, 0.0, kDt});
    if (k == 0) {
      EXPECT_TRUE(tracker.velocity_hints().empty());
    }
  }
  const auto hints = tracker.velocity_hints();
  ASSERT_EQ(hints.size(), 1u);
  const Track* t = track_near(tracker.tracks(), Eigen::Vector2d(hints[0].x_m, hints[0].z_m), 0.01);
  ASSERT_NE(t, nullptr);
  EXPECT_NEAR(hints[0].vx_mps, v * dir.x(), 0.3);
  EXPECT_NEAR(hints[0].vz_mps, v * dir.y(), 0.3);
  EXPECT_DOUBLE_EQ(hints[0].vx_mps, t->state(2));
  EXPECT_DOUBLE_EQ(hints[0].half_length_m, 0.5 * t->extent[0]);
  EXPECT_DOUBLE_EQ(hints[0].half_width_m, 0.5 * t->extent[1]);
  EXPECT_DOUBLE_EQ(hints[0].axis_rad, t->axis_angle_rad);
  EXPECT_DOUBLE_EQ(hints[0].var_vx, t->covariance(2, 2));
  EXPECT_DOUBLE_EQ(hints[0].cov_vxvz, t->covariance(2, 3));
  EXPECT_GT(hints[0].var_vz, 0.0);
}

TEST(ObjectTracker, AStaticBoxSeenFromATurningEgoStaysStatic) {
  // The ego drives a circle (8 m/s, 0.3 rad/s); a parked car's track must stay at 0 m/s: the ego
  // motion is compensated exactly.
  ObjectConfig config;
  const SensorView view;
  ObjectTracker tracker(config, view);
  Eigen::Vector2d ego(0, 0);
  double ego_heading = kPi / 2;  // world: ego faces +y
  const Eigen::Vector2d car_world(-3.0, 14.0);  // drifts from -12 to +14 deg of bearing as the ego turns left
  const double v = 8.0, w = 0.3;
  double worst = 0;
  int tracked = 0;
  for (int k = 0; k < 30; ++k) {
    if (k > 0) {  // exact arc over dt
      const double psi = w * kDt, chord = 2 * v * kDt * std::sin(psi / 2) / psi;
      ego += chord * Eigen::Vector2d(std::cos(ego_heading + psi / 2), std::sin(ego_heading + psi / 2));
      ego_heading += psi;
    }
    // The car in the ego frame: x right, z forward.
    const Eigen::Vector2d d = car_world - ego;
    const Eigen::Vector2d fwd(std::cos(ego_heading), std::sin(ego_heading)), right(fwd.y(), -fwd.x());
    test::BoxWorld car{{d.dot(right), d.dot(fwd)}, 0.3 - (ego_heading - kPi / 2)};
    const auto points = car.visible_points(view, 0.03);
    std::vector<Cluster> clusters{bin_points(points, config.cell_m)};
    const auto& tracks = tracker.step(clusters, grid::Odometry{v, w, kDt});
    // Tracks of at least 5 frames: a track started as the car passes the camera at 2 m (frame 29,
    // its earlier track lost there) has only its first two views' velocity.
    if (const Track* t = track_near(tracks, car.centre, 3.0); t && k > 10 && t->age >= 5) {
      ++tracked;
      worst = std::max(worst, t->speed_mps());
    }
  }
  // A rotation left out would move it by about yaw rate x range, 3 m/s.
  EXPECT_GT(tracked, 10);
  EXPECT_LT(worst, 0.2);
}

// A track of one hypothesis, extents (4, 2) m, every variance 0.01.
Track box_track(double axis_angle_rad) {
  Track t;
  t.state = Eigen::VectorXd::Zero(6);
  t.state.tail<2>() = Eigen::Vector2d(4.0, 2.0);
  t.covariance = 0.01 * Eigen::MatrixXd::Identity(6, 6);
  t.hypotheses = {MotionHypothesis{t.state, t.covariance, 1.0, 1.0}};
  t.axis_angle_rad = axis_angle_rad;
  t.extent = {4.0, 2.0};
  return t;
}

TEST(TurnAxes, ATurnWidensEachExtentByTheOtherTimesTheSineOfTheTurn) {
  Track t = box_track(0.0);
  turn_axes(t, 30.0 * kPi / 180, 1.0);
  EXPECT_NEAR(t.axis_angle_rad, 30.0 * kPi / 180, 1e-12);
  EXPECT_NEAR(t.covariance(4, 4), 0.01 + std::pow(2.0 * 0.5, 2), 1e-12);  // the length, by the width's 2 m
  EXPECT_NEAR(t.covariance(5, 5), 0.01 + std::pow(4.0 * 0.5, 2), 1e-12);  // the width, by the length's 4 m
  EXPECT_NEAR(t.covariance(0, 0), 0.01, 1e-12);                           // the centre is not touched
  EXPECT_DOUBLE_EQ(t.extent[0], 4.0);

  // 120 deg is a turn of 30 the other way with the axes swapped: the 2 m extent is now the first.
  Track u = box_track(0.0);
  turn_axes(u, 120.0 * kPi / 180, 1.0);
  EXPECT_DOUBLE_EQ(u.extent[0], 2.0);
  EXPECT_NEAR(u.covariance(4, 4), 0.01 + std::pow(4.0 * 0.5, 2), 1e-12);
  EXPECT_NEAR(u.covariance(5, 5), 0.01 + std::pow(2.0 * 0.5, 2), 1e-12);

  // No turn (mod pi) or no noise: only the angle moves.
  for (const auto& [angle, noise] : {std::pair{kPi, 1.0}, std::pair{0.3, 0.0}}) {
    Track w = box_track(0.0);
    turn_axes(w, angle, noise);
    EXPECT_NEAR(w.covariance(4, 4), 0.01, 1e-12) << angle << " rad, noise " << noise;
    EXPECT_NEAR(w.covariance(5, 5), 0.01, 1e-12) << angle << " rad, noise " << noise;
  }
}

// A car turning left on a circle of 15 m radius at 7.2 m/s (0.48 rad/s, 1.4 deg a frame, 3.5 m/s^2
// across: an urban turn) from 16 m ahead, left of a standing ego, through 55 deg; perfect points and
// the stereo sensor's noise told: the axes turn with the car every frame. Returns the mean error of
// its extents (|length error| + |width error|, m) and of its speed (m/s) over frames 15-39, with
// objects.turn_extent_noise at `noise`. Each ground point stands for the image rows above it (a
// car's side at 16 m is about 50 rows high), so that a face's ranked end (face_end_rank_points) is
// a few points of its foot, as on the bench, not 0.75 m of it.
constexpr int kRowsPerPoint = 40;
std::pair<double, double> turning_car_errors(double noise) {
  ObjectConfig config;
  config.turn_extent_noise = noise;
  const SensorView view;
  ObjectTracker tracker(config, view);
  double extent_error = 0, speed_error = 0;
  int n = 0;
  std::set<int> ids;
  for (int k = 0; k < 40; ++k) {
    const double omega = 55.0 * kPi / 180 / (40 * kDt), phi = -115.0 * kPi / 180 + omega * kDt * k;  // counter-clockwise
    const Eigen::Vector2d centre = Eigen::Vector2d(0.0, 30.0) + 15.0 * Eigen::Vector2d(std::cos(phi), std::sin(phi));
    const double heading = phi + kPi / 2;
    const test::BoxWorld car{centre, heading};
    Cluster cells = bin_points(car.visible_points(view, 0.03), config.cell_m);
    for (CellPoint& c : cells) c.points *= kRowsPerPoint;
    const auto& tracks = tracker.step({cells}, grid::Odometry{0.0, 0.0, kDt});
    const Track* track = track_near(tracks, centre, 3.0);
    if (k < 2) continue;  // tentative until its second view
    EXPECT_NE(track, nullptr) << "frame " << k;
    if (!track) continue;
    ids.insert(track->id);
    if (k >= 15) {
      const double along = std::abs(std::cos(track->axis_angle_rad - heading));  // which extent is the length
      const double length = along > 0.5 ? track->extent[0] : track->extent[1], width = along > 0.5 ? track->extent[1] : track->extent[0];
      extent_error += std::abs(length - 4.5) + std::abs(width - 1.8);
      speed_error += std::abs(track->speed_mps() - 15.0 * omega);
      ++n;
    }
  }
  EXPECT_EQ(ids.size(), 1u);
  EXPECT_EQ(n, 25);
  return {extent_error / std::max(n, 1), speed_error / std::max(n, 1)};
}

TEST(ObjectTracker, ATurningCarKeepsItsExtentsWhileItsAxesTurn) {
  // The widening cannot tell a real turn from axes that were wrong, so a turning car's extents are
  // a little looser with it; its speed is not worse. Measured: extents 0.278 m off, 0.288 on;
  // speed 0.296 m/s off, 0.265 on.
  const auto [extent_off, speed_off] = turning_car_errors(0.0);
  const auto [extent_on, speed_on] = turning_car_errors(ObjectConfig{}.turn_extent_noise);
  EXPECT_LT(extent_on, 0.4) << "off " << extent_off << " m, on " << extent_on << " m";
  EXPECT_LT(extent_on, extent_off + 0.1) << "off " << extent_off << " m, on " << extent_on << " m";
  EXPECT_LT(speed_on, speed_off + 0.02) << "off " << speed_off << " m/s, on " << speed_on << " m/s";
}

TEST(ObjectTracker, ASeededRunRepeatsAndTracksDieOutOfView) {
  ObjectConfig config;
  const SensorView view;
  auto run = [&] {
    ObjectTracker tracker(config, view);
    std::vector<double> out;
    for (int k = 0; k < 60; ++k) {
      test::BoxWorld car{{4.0 - 0.6 * k, 12.0}, 0.0};  // 12 m/s to the left, leaves the view
      std::vector<Cluster> clusters;
      const auto points = car.visible_points(view, 0.03);
      if (points.size() > 10) clusters.push_back(bin_points(points, config.cell_m));
      const auto& tracks = tracker.step(clusters, grid::Odometry{0.0, 0.0, kDt});
      for (const Track& t : tracks) out.push_back(t.state(0));
      if (k == 59) {
        EXPECT_TRUE(tracks.empty());
      }
    }
    return out;
  };
  EXPECT_EQ(run(), run());
}

TEST(ObjectTracker, ATrackCoastsThroughTheColumnsWithoutDepthAndDiesAtTheImagesEdge) {
  // A car driving left at 6 m/s, 12 m ahead: it leaves the depth wedge (x/z < tan_left) while the
  // image still sees it (x/z >= tan_image_left, 1.3 m of its path); there the track coasts on its
  // velocity.
  ObjectConfig config;
  config.max_misses = 100;  // only the view ends it
  const SensorView view;
  ObjectTracker tracker(config, view);
  int coasted_in_image = 0;
  bool deleted_beyond_image = false;
  for (int k = 0; k < 60; ++k) {
    test::BoxWorld car{{4.0 - 0.3 * k, 12.0}, 0.0};
    std::vector<Cluster> clusters;
    const auto points = car.visible_points(view, 0.03);
    if (points.size() > 10) clusters.push_back(bin_points(points, config.cell_m));
    const auto& tracks = tracker.step(clusters, grid::Odometry{0.0, 0.0, kDt});
    double right_edge_tan = -1e9;  // the car's rightmost corner, as the camera sees it
    for (const Eigen::Vector2d& c : car.corners()) right_edge_tan = std::max(right_edge_tan, c.x() / c.y());
    const bool beyond_depth = right_edge_tan < view.tan_left, beyond_image = right_edge_tan < view.tan_image_left - 0.05;
    if (beyond_depth && !beyond_image && !tracks.empty()) {
      ASSERT_EQ(tracks.size(), 1u);
      EXPECT_EQ(tracks[0].status, TrackStatus::kCoasting);
      EXPECT_NEAR(tracks[0].position().x(), car.centre.x(), 0.3) << "frame " << k;
      ++coasted_in_image;
    }
    if (beyond_image) deleted_beyond_image = tracks.empty();
  }
  EXPECT_GE(coasted_in_image, 3);
  EXPECT_TRUE(deleted_beyond_image);
}

TEST(ObjectTracker, TwoFragmentsOfOneCarAreOneMeasurement) {
  // After the track is confirmed, the car's side splits into a front and a rear cluster: the track
  // keeps its speed and no second track starts.
  ObjectConfig config;
  const SensorView view;
  ObjectTracker tracker(config, view);
  const double v = 2.0;  // m/s, to the right
  std::set<int> ids;
  double last_error = 1e9;
  for (int k = 0; k < 30; ++k) {
    const test::BoxWorld car{{-3.0 + v * kDt * k, 12.0}, 0.0};
    const auto points = car.visible_points(view, 0.03);
    std::vector<Eigen::Vector2d> front, rear;
    for (const auto& p : points) (p.x() > car.centre.x() ? front : rear).push_back(p);
    std::vector<Cluster> clusters;
    if (k < 10) clusters.push_back(bin_points(points, config.cell_m));
    else clusters = {bin_points(front, config.cell_m), bin_points(rear, config.cell_m)};
    const auto& tracks = tracker.step(clusters, grid::Odometry{0.0, 0.0, kDt});
    int reported = 0;
    for (const Track& t : tracks) reported += t.reported();
    if (k >= 10) {
      EXPECT_EQ(reported, 1) << "frame " << k;
    }
    for (const Track& t : tracks)
      if (t.reported()) ids.insert(t.id), last_error = std::abs(t.speed_mps() - 2.0);
  }
  EXPECT_EQ(ids.size(), 1u);
  EXPECT_LT(last_error, 0.1);
}

TEST(InsideBoxOrItsSmear, APointInFrontOfTheBoxIsInsideWithinTheReachAlongItsRay) {
  // A 4.5 x 1.8 m box along z, centred 10 m ahead: its near face at z = 7.75.
  Track t;
  t.state = Eigen::VectorXd::Zero(6);
  t.state.head<2>() = Eigen::Vector2d(0.0, 10.0);
  t.extent = {4.5, 1.8};
  t.axis_angle_rad = kPi / 2;
  const Eigen::Vector2d ahead(0.0, 7.0);  // 0.75 m in front of the face, on the ray through the box
  EXPECT_FALSE(inside_box_or_its_smear(t, ahead, 0.0, 0.0));
  EXPECT_FALSE(inside_box_or_its_smear(t, ahead, 0.0, 0.7));
  EXPECT_TRUE(inside_box_or_its_smear(t, ahead, 0.0, 0.8));
  EXPECT_TRUE(inside_box_or_its_smear(t, ahead, 0.5, 0.3));  // the margin takes 0.5 m, the reach the rest
  // Beside the box, its ray passes the box by: no reach brings it in.
  EXPECT_FALSE(inside_box_or_its_smear(t, {3.0, 7.0}, 0.0, 50.0));
  // Beyond the box (farther from the camera), the smear does not reach back towards it.
  EXPECT_FALSE(inside_box_or_its_smear(t, {0.0, 13.0}, 0.0, 50.0));
  // Oblique rays: from (1.2, 6) the points (1.2, 6) + s (0.196, 0.981) never come within the box's
  // |x| <= 0.9; from (-0.5, 6), x = -0.5 - 0.083 s and z = 6 + 0.997 s, in the box from s = 1.76
  // (z = 7.75, x = -0.65).
  EXPECT_FALSE(inside_box_or_its_smear(t, {1.2, 6.0}, 0.0, 50.0));
  EXPECT_FALSE(inside_box_or_its_smear(t, {-0.5, 6.0}, 0.0, 1.7));
  EXPECT_TRUE(inside_box_or_its_smear(t, {-0.5, 6.0}, 0.0, 1.8));
}

// A standing ego's tracker with `config` over `frames` frames, frame k showing the clusters
// `clusters_at(k)`; `each(k, tracks)` sees every frame's tracks.
struct StandingEgoRun {
  std::set<int> reported_ids;     // every track reported in some frame
  std::size_t reported_last = 0;  // the tracks reported in the last frame
};
StandingEgoRun run_standing_ego(const ObjectConfig& config, int frames, const std::function<std::vector<Cluster>(int)>& clusters_at,
                                const std::function<void(int, const std::vector<Track>&)>& each = {}) {
  ObjectTracker tracker(config, SensorView{});
  StandingEgoRun run;
  for (int k = 0; k < frames; ++k) {
    const auto& tracks = tracker.step(clusters_at(k), grid::Odometry{0.0, 0.0, kDt});
    run.reported_last = 0;
    for (const Track& t : tracks)
      if (t.reported()) run.reported_ids.insert(t.id), ++run.reported_last;
    if (each) each(k, tracks);
  }
  return run;
}

TEST(ObjectTracker, TheSmearInFrontOfAFaceStartsNoTrack) {
  // A car drives away at 8 m/s, 2 m right of the camera, seen at its rear face; from frame 15 on
  // the reconstruction cuts the points SGBM smeared 1.2-1.4 m in front of that face (a 1 m strip)
  // off as a cluster of their own. That is 0.7-0.9 m beyond the box's 0.5 m margin, within one
  // sigma of the depth noise (1.1 m at 14 m, 2.3 m at 20 m): the strip is the face's, and no track
  // starts on it. With the smear's reach off, it starts one.
  auto tracks_seen = [](double smear_sigmas) {
    ObjectConfig config;
    config.merge_smear_sigmas = smear_sigmas;
    const SensorView view;
    return run_standing_ego(config, 30, [&](int k) {
             const test::BoxWorld car{{2.0, 14.0 + 8.0 * kDt * k}, kPi / 2};
             std::vector<Cluster> clusters{bin_points(car.visible_points(view, 0.03), config.cell_m)};
             if (k >= 15) {
               const double face = car.centre.y() - 2.25;
               std::vector<Eigen::Vector2d> strip;
               for (double x = 1.5; x <= 2.5; x += 0.03)
                 for (double gap = 1.2; gap <= 1.4; gap += 0.05) strip.emplace_back(x, face - gap);
               clusters.push_back(bin_points(strip, config.cell_m));
             }
             return clusters;
           }).reported_ids.size();
  };
  EXPECT_EQ(tracks_seen(ObjectConfig{}.merge_smear_sigmas), 1u);
  EXPECT_GT(tracks_seen(0.0), 1u);
}

TEST(ObjectTracker, ATrucksBoxGrowsAsItsSideComesIntoView) {
  // A 12 m truck in the next lane drives 1 m/s faster than the ego (9 against 8 m/s), its rear 10 m
  // ahead. For 80 frames a car beside it hides all but the rear 3 m of its side; then the whole side
  // is seen. The established track keeps only the cells near its box (the rest of a joined cluster
  // is someone else's), but cells beyond its front end, more than its smear along their rays, say
  // the truck goes on there: that end is no end seen, and the box grows towards them. Without that
  // it grew by 0.02 m a frame (3.2 m 12 frames after the reveal); with it, 7.7 m within two frames.
  // Then it stops: the side lies within 8 deg of the ray, and beyond 7.7 m it is within the 1-sigma
  // smear of the box's front end (3 m at 24 m), which no view can tell from the truck.
  ObjectConfig config;
  const SensorView view;
  ObjectTracker tracker(config, view);
  std::set<int> ids;
  for (int k = 0; k < 100; ++k) {
    const test::BoxWorld truck{{-3.5, 16.0 + 1.0 * kDt * k}, kPi / 2, 12.0, 2.5};
    const double rear = truck.centre.y() - 6.0;
    std::vector<Eigen::Vector2d> points;
    for (const Eigen::Vector2d& p : truck.visible_points(view, 0.03))
      if (k >= 80 || p.y() < rear + 3.0) points.push_back(p);
    const auto& tracks = tracker.step({bin_points(points, config.cell_m)}, grid::Odometry{8.0, 0.0, kDt});
    if (k < 10) continue;
    int reported = 0;
    for (const Track& t : tracks) {
      if (!t.reported()) continue;
      ++reported;
      ids.insert(t.id);
      EXPECT_NEAR(t.velocity().y(), 9.0, 0.5) << "frame " << k;
      if (k < 80) {
        EXPECT_LT(t.extent[0], 3.5) << "frame " << k;
      }
      if (k >= 83) {
        EXPECT_GT(t.extent[0], 7.0) << "frame " << k;
      }
      EXPECT_NEAR(t.position().y() - 0.5 * t.extent[0], rear, 0.5) << "frame " << k;  // its rear stays
    }
    EXPECT_EQ(reported, 1) << "frame " << k;
  }
  EXPECT_EQ(ids.size(), 1u);
}

TEST(ObjectTracker, ACarInFrontOfAnotherOnTheSameRayKeepsItsOwnTrack) {
  // A 2.5 m wide truck drives away at 10 m/s, its rear face 13 m ahead, tracked from frame 0; from
  // frame 5 a 2 m long car drives 1 m in front of it at the same speed, on the same ray, hiding
  // the middle of the truck's rear face. Each is seen at its rear face only, where its track sits.
  // As they recede, the car's face, 3 m in front of the truck's, comes within the truck's smear
  // (one sigma of depth is 2.5 m at 21 m, 5 m at 30 m) while it stays inside the car's own box: a
  // box that holds the cluster itself owns it, so both keep their tracks to the end.
  ObjectConfig config;
  const SensorView view;
  ObjectTracker tracker(config, view);
  std::set<int> ids;
  for (int k = 0; k < 60; ++k) {
    const double z = 10.0 * kDt * k;
    const test::BoxWorld truck{{0.0, 17.0 + z}, kPi / 2, 8.0, 2.5}, car{{0.0, 11.0 + z}, kPi / 2, 2.0, 1.8};
    std::vector<Eigen::Vector2d> truck_points = truck.visible_points(view, 0.03);
    std::vector<Cluster> clusters;
    if (k >= 5) {
      const double half_tan = 0.9 / (car.centre.y() - 1.0);  // the car's rear face hides |x / z| below this
      std::vector<Eigen::Vector2d> seen;
      for (const auto& p : truck_points)
        if (std::abs(p.x() / p.y()) > half_tan) seen.push_back(p);
      truck_points = seen;
      clusters.push_back(bin_points(car.visible_points(view, 0.03), config.cell_m));
    }
    clusters.insert(clusters.begin(), bin_points(truck_points, config.cell_m));
    const auto& tracks = tracker.step(clusters, grid::Odometry{0.0, 0.0, kDt});
    if (k < 15) continue;
    const Track* on_truck = track_near(tracks, {0.0, truck.centre.y() - 4.0}, 1.0);
    const Track* on_car = track_near(tracks, {0.0, car.centre.y() - 1.0}, 1.0);
    ASSERT_TRUE(on_truck && on_car && on_truck != on_car) << "frame " << k;
    ids.insert(on_truck->id), ids.insert(on_car->id);
    EXPECT_EQ(on_car->status, TrackStatus::kConfirmed) << "frame " << k;
    EXPECT_EQ(on_truck->status, TrackStatus::kConfirmed) << "frame " << k;
  }
  EXPECT_EQ(ids.size(), 2u);
}

TEST(ObjectTracker, AWalkerInFrontOfAnotherIsNotTheOthersSmear) {
  // A walker stands 10.8 m ahead; from frame 20 on a second one stands 0.8 m in front of it, on the
  // same ray (pedestrians_passing's crossing walkers). The near one is within the far one's margin
  // and smear (0.5 m + 0.65 m at 10.8 m), but a walker's box is narrower across the ray than a
  // vehicle's face (objects.face_min_width_m): its smear is not counted, and the near walker gets a
  // track of its own. Counted (face_min_width_m 0), it is taken as the far one's fragment.
  auto tracks_seen = [](double face_min_width_m) {
    ObjectConfig config;
    config.face_min_width_m = face_min_width_m;
    const SensorView view;
    ObjectTracker tracker(config, view);
    const test::BoxWorld far{{0.0, 10.8}, 0.0, 0.5, 0.5}, near{{0.0, 10.0}, 0.0, 0.5, 0.5};
    std::size_t reported = 0;
    for (int k = 0; k < 40; ++k) {
      std::vector<Cluster> clusters{bin_points(far.visible_points(view, 0.03), config.cell_m)};
      if (k >= 20) clusters.push_back(bin_points(near.visible_points(view, 0.03), config.cell_m));
      const auto& tracks = tracker.step(clusters, grid::Odometry{0.0, 0.0, kDt});
      reported = static_cast<std::size_t>(std::count_if(tracks.begin(), tracks.end(), [](const Track& t) { return t.reported(); }));
    }
    return reported;
  };
  EXPECT_EQ(tracks_seen(ObjectConfig{}.face_min_width_m), 2u);
  EXPECT_EQ(tracks_seen(0.0), 1u);
}

// A line of points across the ray at depth z, from x0 to x1, every 3 cm: a face seen head-on.
std::vector<Eigen::Vector2d> face_points(double z, double x0, double x1) {
  std::vector<Eigen::Vector2d> points;
  for (double x = x0; x <= x1 + 1e-9; x += 0.03) points.emplace_back(x, z);
  return points;
}

// The tracks reported over 40 frames of a standing ego whose frame k shows the given faces (each a
// cluster), with objects.face_step_m as given.
std::size_t tracks_of_faces(double face_step_m, const std::function<std::vector<std::vector<Eigen::Vector2d>>(int)>& faces) {
  ObjectConfig config;
  config.face_step_m = face_step_m;
  return run_standing_ego(config, 40, [&](int k) {
           std::vector<Cluster> clusters;
           for (const auto& face : faces(k)) clusters.push_back(bin_points(face, config.cell_m));
           return clusters;
         }).reported_ids.size();
}

// How many tracks a car seen from behind gets, its rear face and the cabin's rear face 0.65 m
// behind it (the bench's car: the boot's step) in two clusters from the first frame on. The car
// drives away at 2 m/s from 5 m ahead; the cabin is 4 % narrower than the body.
std::size_t tracks_of_a_car_from_behind(double face_step_m) {
  return tracks_of_faces(face_step_m, [](int k) {
    const double rear = 5.0 + 2.0 * kDt * k;
    return std::vector<std::vector<Eigen::Vector2d>>{face_points(rear, -0.86, 0.86), face_points(rear + 0.65, -0.77, 0.77)};
  });
}

TEST(ObjectTracker, ACarsRearAndItsCabinBehindItAreOneTrackFromTheFirstFrame) {
  // Both faces are new in frame 0: the nearer starts a track and the farther, 0.65 m behind it on
  // its rays (within objects.face_step_m), joins its birth; later frames take it as a fragment.
  // Without the step each face has its track for the whole run.
  EXPECT_EQ(tracks_of_a_car_from_behind(ObjectConfig{}.face_step_m), 1u);
  EXPECT_EQ(tracks_of_a_car_from_behind(0.0), 2u);
}

// An oncoming car, 1.5 m left of the camera's axis, approaching at 8 m/s from 30 m: its bumper face
// is tracked alone for 20 frames; then its windscreen face, 1.4 m behind the bumper (the bonnet's
// step), is seen as a cluster of its own. Returns how many tracks were reported.
std::size_t tracks_of_an_oncoming_car(double face_step_m) {
  return tracks_of_faces(face_step_m, [](int k) {
    const double bumper = 30.0 - 8.0 * kDt * k;
    std::vector<std::vector<Eigen::Vector2d>> faces{face_points(bumper, -2.4, -0.6)};
    if (k >= 20) faces.push_back(face_points(bumper + 1.4, -2.3, -0.7));
    return faces;
  });
}

TEST(ObjectTracker, AnOncomingCarsWindscreenBehindItsBumperStartsNoTrack) {
  EXPECT_EQ(tracks_of_an_oncoming_car(ObjectConfig{}.face_step_m), 1u);
  EXPECT_EQ(tracks_of_an_oncoming_car(0.0), 2u);
}

// A car driving away at 2 m/s from 5 m ahead, over 40 frames: its cabin's rear face seen alone in
// frame 0 and its rear face, 0.65 m nearer (the boot's step), from frame 1 on.
std::size_t tracks_of_a_car_whose_rear_shows_late(bool merge_vehicle_tracks) {
  ObjectConfig config;
  config.merge_vehicle_tracks = merge_vehicle_tracks;
  const auto rear = [](int k) { return 5.0 + 2.0 * kDt * k; };
  return run_standing_ego(
      config, 40,
      [&](int k) {
        std::vector<Cluster> clusters{bin_points(face_points(rear(k) + 0.65, -0.77, 0.77), config.cell_m)};
        if (k >= 1) clusters.push_back(bin_points(face_points(rear(k), -0.86, 0.86), config.cell_m));
        return clusters;
      },
      [&](int k, const std::vector<Track>& tracks) {
        if (!merge_vehicle_tracks || k < 2) return;
        EXPECT_EQ(std::count_if(tracks.begin(), tracks.end(), [](const Track& t) { return t.reported(); }), 1) << "frame " << k;
        // The rear's box, the wider face, under the cabin's id, the one measured longer.
        EXPECT_EQ(tracks.front().id, 1) << "frame " << k;
        EXPECT_NEAR(tracks.front().position().y(), rear(k), 0.4) << "frame " << k;
      }).reported_last;
}

TEST(ObjectTracker, ACarsRearSeenAFrameAfterItsCabinStartsNoSecondTrack) {
  // The rear face lies in front of the cabin's track, not behind it (the step takes only the cells
  // behind a face), so it starts a track; once both are measured, the smaller box is dropped and
  // the wider one goes on under the older id.
  EXPECT_EQ(tracks_of_a_car_whose_rear_shows_late(true), 1u);
  EXPECT_EQ(tracks_of_a_car_whose_rear_shows_late(false), 2u);
}

// A car (4.5 x 1.8 m) seen obliquely, heading 45 deg to the right at 3 m/s from 14 m ahead, and a
// fragment of it, a 0.8 x 0.4 m patch at its centre, seen as a cluster of its own from frame 0, over
// 4 frames: both start tracks in frame 0 (a car seen obliquely shows no face step), both are
// confirmed in frame 1, and from frame 2 the patch lies in the car's confirmed box, a fragment of its
// measurement.
std::size_t tracks_of_a_car_and_its_fragment(bool merge_vehicle_tracks) {
  ObjectConfig config;
  config.merge_vehicle_tracks = merge_vehicle_tracks;
  const SensorView view;
  const Eigen::Vector2d heading(std::cos(0.25 * kPi), std::sin(0.25 * kPi));
  return run_standing_ego(config, 4, [&](int k) {
           const test::BoxWorld car{Eigen::Vector2d(-2.5, 14.0) + 3.0 * kDt * k * heading, 0.25 * kPi, 4.5, 1.8};
           std::vector<Eigen::Vector2d> fragment = face_points(car.centre.y() - 0.2, car.centre.x() - 0.4, car.centre.x() + 0.4);
           for (const Eigen::Vector2d& p : face_points(car.centre.y() + 0.2, car.centre.x() - 0.4, car.centre.x() + 0.4)) fragment.push_back(p);
           return std::vector<Cluster>{bin_points(car.visible_points(view, 0.03), config.cell_m), bin_points(fragment, config.cell_m)};
         }).reported_last;
}

TEST(ObjectTracker, AFragmentInsideACarsBoxIsMergedIntoItsTrack) {
  EXPECT_EQ(tracks_of_a_car_and_its_fragment(true), 1u);
  EXPECT_EQ(tracks_of_a_car_and_its_fragment(false), 2u);
}

TEST(ObjectTracker, TwoCarsSideBySideKeepTheirTracks) {
  // Two cars 3.5 m apart across the ray (next lanes), driving away together at 2 m/s from 8 m: on
  // no ray of each other's box, both tracks stay.
  ObjectConfig config;
  const SensorView view;
  ObjectTracker tracker(config, view);
  for (int k = 0; k < 30; ++k) {
    const double rear = 8.0 + 2.0 * kDt * k;
    std::vector<Cluster> clusters{bin_points(face_points(rear, -2.65, -0.85), config.cell_m),
                                  bin_points(face_points(rear + 0.6, 0.85, 2.65), config.cell_m)};
    const auto& tracks = tracker.step(clusters, grid::Odometry{0.0, 0.0, kDt});
    if (k >= 2) {
      EXPECT_TRUE(track_near(tracks, {-1.75, rear}, 0.8)) << "frame " << k;
      EXPECT_TRUE(track_near(tracks, {1.75, rear + 0.6}, 0.8)) << "frame " << k;
    }
  }
}

TEST(ObjectTracker, AWalkerBehindACarSeenFromItsSideKeepsATrackOfItsOwn) {
  // A small car (3 x 1.8 m, no wider across the ray than a vehicle's face) crosses from left to
  // right at 4 m/s, its far side 13.8 m ahead; from frame 20, the car's track established, a
  // walker stands on its rays 1.2 m behind that side, beyond the box's margin but within
  // objects.face_step_m of it. The walker has a track of its own while the car passes in front of
  // it: a car seen from its side shows no step along the ray, and an established box keeps only
  // the cells near it (the rest of a measurement starts tracks).
  ObjectConfig config;
  const SensorView view;
  ObjectTracker tracker(config, view);
  for (int k = 0; k < 30; ++k) {
    const test::BoxWorld car{{-3.0 + 4.0 * kDt * k, 12.9}, 0.0, 3.0, 1.8};
    std::vector<Cluster> clusters{bin_points(car.visible_points(view, 0.03), config.cell_m)};
    if (k >= 20) clusters.push_back(bin_points(face_points(15.0, -0.25, 0.25), config.cell_m));
    const auto& tracks = tracker.step(clusters, grid::Odometry{0.0, 0.0, kDt});
    if (k >= 21 && k <= 23) {
      EXPECT_TRUE(track_near(tracks, {0.0, 15.0}, 0.6)) << "frame " << k;
      EXPECT_TRUE(track_near(tracks, car.centre, 1.5)) << "frame " << k;
    }
  }
}

}  // namespace
}  // namespace pgt::objects
