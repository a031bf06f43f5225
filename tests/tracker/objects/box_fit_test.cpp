#include "tracker/objects/box_fit.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "tests/tracker/objects/box_world.h"

namespace pgt::objects {
namespace {

constexpr double kPi = 3.14159265358979323846;
double rad(double deg) { return deg * kPi / 180.0; }
double mod90_difference_deg(double a_rad, double b_rad) {
  double d = std::fmod(std::abs(a_rad - b_rad) * 180.0 / kPi, 90.0);
  return std::min(d, 90.0 - d);
}

SensorView wide_view() {
  SensorView v;
  v.tan_left = -1.0, v.tan_right = 1.0;
  return v;
}

TEST(BinPoints, KeepsTheMeanOfEachCellInOrder) {
  const Cluster c = bin_points({{0.01, 0.02}, {0.03, 0.04}, {0.25, 0.05}}, 0.1);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0].points, 2);
  EXPECT_NEAR(c[0].xz.x(), 0.02, 1e-12);
  EXPECT_NEAR(c[0].xz.y(), 0.03, 1e-12);
  EXPECT_EQ(c[1].points, 1);
}

TEST(BinPoints, KeepsTheHighestPointOfEachCell) {
  const Cluster c = bin_points({{0.01, 0.02}, {0.03, 0.04}, {0.25, 0.05}}, 0.1, {0.4, 1.3, 0.2});
  ASSERT_EQ(c.size(), 2u);
  EXPECT_DOUBLE_EQ(c[0].top_m, 1.3);
  EXPECT_DOUBLE_EQ(c[1].top_m, 0.2);
  EXPECT_DOUBLE_EQ(highest_m(c), 1.3);
  // Without heights nothing is known, and no test of height holds a cluster back.
  const Cluster unknown = bin_points({{0.01, 0.02}}, 0.1);
  EXPECT_EQ(highest_m(unknown), std::numeric_limits<double>::infinity());
}

TEST(LShape, FindsTheHeadingOfTheVisibleL) {
  for (const double heading : {0.0, 20.0, 45.0, 70.0, 135.0, 160.0}) {
    test::BoxWorld car{{2.0, 15.0}, rad(heading)};
    const Cluster c = bin_points(car.visible_points(wide_view(), 0.02), 0.05);
    EXPECT_LT(mod90_difference_deg(l_shape_angle(c, 1.0, 0.01), rad(heading)), 0.5) << heading;
  }
}

// Stereo points smeared along their rays (depth noise), binned on the object layer's 0.1 m lattice:
// distances to an edge below a cell are the lattice's, not the object's, and the closeness criterion
// that rewards them (Zhang et al.'s 0.01 m, made for lidar) often picks the angle of a few lucky
// cells. With the floor at a cell and a half the oblique cars' L is found (docs/tracks.md, "The
// L-shape fit's floor distance"). 120 views: six headings, 20 draws of the smear each.
TEST(LShape, WithTheFloorDistanceAtTheLatticeObliqueCarsSmearedInDepthAreFound) {
  std::vector<double> errors_lattice, errors_lidar;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    std::mt19937 rng(seed);  // its raw numbers are the standard's; std::normal_distribution's are not
    auto depth_noise = [&rng]() {  // Box-Muller, sigma 0.3 m along the ray
      const double u1 = (static_cast<double>(rng()) + 1.0) / 4294967296.0, u2 = static_cast<double>(rng()) / 4294967296.0;
      return 0.3 * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
    };
    for (const double heading : {30.0, 45.0, 60.0, 120.0, 135.0, 150.0}) {
      test::BoxWorld car{{3.0, 12.0}, rad(heading)};
      std::vector<Eigen::Vector2d> points;
      for (const Eigen::Vector2d& p : car.visible_points(wide_view(), 0.01)) points.push_back(p + depth_noise() * p.normalized());
      const Cluster c = bin_points(points, 0.1);
      errors_lattice.push_back(mod90_difference_deg(l_shape_angle(c, 2.0, 0.15), rad(heading)));
      errors_lidar.push_back(mod90_difference_deg(l_shape_angle(c, 2.0, 0.01), rad(heading)));
    }
  }
  std::sort(errors_lattice.begin(), errors_lattice.end());
  std::sort(errors_lidar.begin(), errors_lidar.end());
  const std::size_t median = errors_lattice.size() / 2, p90 = errors_lattice.size() * 9 / 10;
  EXPECT_LT(errors_lattice[median], 3.5);  // 2.4 deg
  EXPECT_LT(errors_lattice[p90], 9.0);     // 6.0
  EXPECT_GT(errors_lidar[p90], 18.0);      // with 0.01 m: 29.6 (median 4.0)
}

TEST(Ends, TheFacingEndsAreSeenAndAnEndCutByTheViewIsNot) {
  const SensorView view = wide_view();
  ObjectConfig config;
  // A car crossing 15 m ahead, side on (heading 180 deg): its near side faces the camera, so both
  // ends along its length are seen; across it, only the near side (the lo end along a2 = +z) is.
  test::BoxWorld car{{0.0, 15.0}, kPi};
  const Cluster c = bin_points(car.visible_points(view, 0.02), 0.05);
  const Box box = box_at(c, 0.0, 2, 0.05);  // a1 = +x (along the length), a2 = +z
  const EndsSeen seen = ends_seen(c, box, view, config);
  EXPECT_TRUE(seen.seen[0][0]);
  EXPECT_TRUE(seen.seen[0][1]);
  EXPECT_TRUE(seen.seen[1][0]);    // the near side, z = 14.1, faces the camera
  EXPECT_FALSE(seen.seen[1][1]);   // the far side is hidden, and the camera faces neither end face

  // The same car half out of the view on the right: its right end is cut by the view's edge.
  SensorView narrow = view;
  narrow.tan_right = 1.0 / 15.0;  // the edge at x = 1 m on z = 15
  const Cluster cut = bin_points(car.visible_points(narrow, 0.02), 0.05);
  const Box cut_box = box_at(cut, 0.0, 2, 0.05);
  const EndsSeen cut_seen = ends_seen(cut, cut_box, narrow, config);
  EXPECT_TRUE(cut_seen.seen[0][0]);
  EXPECT_FALSE(cut_seen.seen[0][1]);
}

// A rear face 12 m ahead, seen head-on: 18 cells across of 50 points each, and in front of it the
// few points SGBM puts there (follow_leader's leader: 6-14 of 4,900 points up to 0.2 m in front).
Cluster rear_face_with_strays(int stray_points) {
  Cluster c;
  for (int k = 0; k < 18; ++k) c.push_back({Eigen::Vector2d(-0.85 + 0.1 * k, 12.0), 50});
  for (int k = 0; k < 3; ++k) c.push_back({Eigen::Vector2d(-0.1 + 0.1 * k, 11.8), stray_points});
  return c;
}

TEST(FaceEnds, AHeadOnFaceEndSkipsTheFewPointsInFrontOfIt) {
  const Cluster c = rear_face_with_strays(4);  // 12 stray points, supported by each other
  const Box box = box_at(c, kPi / 2, 2, 0.1);  // first axis along the ray
  EXPECT_NEAR(box.lo[0], 11.8, 1e-9) << "the supported end follows the strays";
  const Box face = with_face_ends(c, box, 25, 1.0);
  EXPECT_NEAR(face.lo[0], 12.0, 1e-9);
  EXPECT_NEAR(face.hi[0], box.hi[0], 1e-12);
  // Across the ray the axis is not head-on: its ends stay.
  EXPECT_NEAR(face.lo[1], box.lo[1], 1e-12);
  EXPECT_NEAR(face.hi[1], box.hi[1], 1e-12);
  // A face narrower than the width (a walker's) keeps its end.
  EXPECT_NEAR(with_face_ends(c, box, 25, 2.0).lo[0], 11.8, 1e-12);
  // 0 points leaves the box, and so does a rank the cluster does not hold.
  EXPECT_NEAR(with_face_ends(c, box, 0, 1.0).lo[0], 11.8, 1e-12);
  EXPECT_NEAR(with_face_ends(c, box, 100000, 1.0).lo[0], 11.8, 1e-12);
  // As many stray points as the rank: they are the face.
  const Cluster dense = rear_face_with_strays(30);
  EXPECT_NEAR(with_face_ends(dense, box_at(dense, kPi / 2, 2, 0.1), 25, 1.0).lo[0], 11.8, 1e-9);
}

TEST(FaceEnds, EndsOfAnAxisFartherFromTheRayThanTheAngleStay) {
  const Cluster c = rear_face_with_strays(4);
  const Box box = box_at(c, kPi / 4, 2, 0.1);  // both axes 45 deg from the ray
  const Box face = with_face_ends(c, box, 25, 1.0, 20.0);
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(face.lo[static_cast<std::size_t>(i)], box.lo[static_cast<std::size_t>(i)], 1e-12);
    EXPECT_NEAR(face.hi[static_cast<std::size_t>(i)], box.hi[static_cast<std::size_t>(i)], 1e-12);
  }
}

// A face seen obliquely: 1.8 m wide, 12 m ahead, its axis 35 deg from the ray, 10 points a cell;
// in front of it along that axis the smear SGBM's disparity tails put there (3 cells of 4 points, up
// to 0.3 m out). Within 90 deg of the ray its end is ranked past the smear; within 20 it is not.
TEST(FaceEnds, AnObliqueFacesEndSkipsTheSmearInFrontOfItWithinTheAngle) {
  const Eigen::Vector2d a1 = axis(kPi / 4, 0), a2 = axis(kPi / 4, 1);
  const Eigen::Vector2d start(2.0, 12.0);
  Cluster c;
  for (int k = 0; k <= 18; ++k) c.push_back({start + 0.1 * k * a2, 10});
  for (int k = 1; k <= 3; ++k) c.push_back({start + 0.9 * a2 - 0.1 * k * a1, 4});
  const Box box = box_at(c, kPi / 4, 2, 0.1);
  const double face = start.dot(a1);
  ASSERT_GT(box.lo[0], 0.0) << "the end faces the camera";
  EXPECT_NEAR(box.lo[0], face - 0.3, 1e-9) << "the supported end follows the smear";
  EXPECT_NEAR(with_face_ends(c, box, 25, 1.0, 90.0).lo[0], face, 1e-9);
  EXPECT_NEAR(with_face_ends(c, box, 25, 1.0, 20.0).lo[0], box.lo[0], 1e-12);
}

TEST(Reference, AnEndSeenAloneIsShiftedByTheKnownExtent) {
  ObjectConfig config;
  SensorView narrow = wide_view();
  narrow.tan_right = 1.0 / 15.0;
  test::BoxWorld car{{0.0, 15.0}, kPi};
  const Cluster cut = bin_points(car.visible_points(narrow, 0.02), 0.05);
  // Known extent 4.5 x 1.8: the left end (x = -2.25) is seen, the centre lies 2.25 m right of it.
  const ReferenceMeasurement m = reference_measurement(cut, 0.0, {4.5, 1.8}, narrow, config);
  EXPECT_EQ(m.anchor[0], -1);
  EXPECT_NEAR(m.centre.x(), 0.0, 0.03);
  EXPECT_NEAR(m.centre.y(), 15.0, 0.03);  // near side 14.1 + half the width
  // Along z the near side alone is seen; its noise is the stereo noise of one end, z^2 sigma_d / (b f).
  EXPECT_EQ(m.anchor[1], -1);
  const double depth_sigma = 14.1 * 14.1 * config.disparity_sigma_px / (narrow.baseline_m * narrow.focal_px);
  EXPECT_NEAR(std::sqrt(m.end_variance[1][0]), std::hypot(depth_sigma, config.position_sigma_floor_m), 0.05);
}

TEST(Reference, AnEndFacingTheCameraHasTheFaceDisparityNoise) {
  ObjectConfig config;
  config.disparity_sigma_px = 1.0, config.face_disparity_sigma_px = 0.3, config.edge_sigma_px = 2.0;
  const SensorView view = wide_view();
  test::BoxWorld car{{3.0, 14.25}, kPi / 2};  // ahead to the right: its rear (z = 12) and left side face the camera
  const Cluster cells = bin_points(car.visible_points(view, 0.02), 0.05);
  const ReferenceMeasurement m = reference_measurement(cells, kPi / 2, {4.5, 1.8}, view, config);
  ASSERT_TRUE(m.ends.seen[0][0]);
  ASSERT_NEAR(m.box.lo[0], 12.0, 0.05);
  // The end's noise is a point's at the middle of the face (x of the box's centre), along the axis (z).
  const Eigen::Vector2d a = axis(kPi / 2, 0);
  const Eigen::Vector2d face_point(m.box.centre().x(), m.box.lo[0]), far_point(m.box.centre().x(), m.box.hi[0]);
  ObjectConfig face = config;
  face.disparity_sigma_px = 0.3;
  EXPECT_NEAR(m.end_variance[0][0], a.dot(stereo_covariance(face_point, view, face) * a), 1e-12);
  // The far end does not face the camera: the disparity noise of a point on a side.
  EXPECT_NEAR(m.end_variance[0][1], a.dot(stereo_covariance(far_point, view, config) * a), 1e-12);
  EXPECT_LT(m.end_variance[0][0], 0.2 * m.end_variance[0][1]);
}

TEST(Reference, AWideHeadOnFaceTakesTheTracksSteadyNoiseANarrowOneDoesNot) {
  ObjectConfig config;
  config.disparity_sigma_px = 1.0, config.face_disparity_sigma_px = 0.3, config.edge_sigma_px = 2.0;
  const SensorView view = wide_view();
  const Eigen::Vector2d a = axis(kPi / 2, 0);
  ObjectConfig steady = config;
  steady.disparity_sigma_px = 0.05;
  ObjectConfig face = config;
  face.disparity_sigma_px = 0.3;
  // A car's rear, 1.8 m wide, straight ahead: head-on and wide, its end at the steady noise.
  test::BoxWorld car{{0.0, 14.25}, kPi / 2};
  const Cluster cells = bin_points(car.visible_points(view, 0.02), 0.05);
  const ReferenceMeasurement m = reference_measurement(cells, kPi / 2, {4.5, 1.8}, view, config, {false, 0.05});
  ASSERT_TRUE(m.ends.seen[0][0]);
  const Eigen::Vector2d face_point(m.box.centre().x(), m.box.lo[0]);
  EXPECT_NEAR(m.end_variance[0][0], a.dot(stereo_covariance(face_point, view, steady) * a), 1e-12);
  // 0 leaves the face's own noise.
  const ReferenceMeasurement plain = reference_measurement(cells, kPi / 2, {4.5, 1.8}, view, config, {false, 0.0});
  EXPECT_NEAR(plain.end_variance[0][0], a.dot(stereo_covariance(face_point, view, face) * a), 1e-12);
  // A walker's back, 0.6 m wide (below face_min_width_m): the face's noise, not the steady one.
  test::BoxWorld walker{{0.0, 10.3}, kPi / 2, 0.6, 0.6};
  const Cluster narrow = bin_points(walker.visible_points(view, 0.02), 0.05);
  const ReferenceMeasurement w = reference_measurement(narrow, kPi / 2, {0.6, 0.6}, view, config, {false, 0.05});
  ASSERT_TRUE(w.ends.seen[0][0]);
  const Eigen::Vector2d back(w.box.centre().x(), w.box.lo[0]);
  EXPECT_NEAR(w.end_variance[0][0], a.dot(stereo_covariance(back, view, face) * a), 1e-12);
}

TEST(Reference, AcrossTheRayAPointHasTheEdgeNoiseOfTheImageColumn) {
  ObjectConfig config;
  config.disparity_sigma_px = 0.5, config.edge_sigma_px = 2.0, config.position_sigma_floor_m = 0.0;
  const SensorView view;
  const Eigen::Matrix2d c = stereo_covariance({0.0, 20.0}, view, config);
  EXPECT_NEAR(std::sqrt(c(0, 0)), 20.0 * 2.0 / view.focal_px, 1e-12);                                  // across: z sigma_e / f
  EXPECT_NEAR(std::sqrt(c(1, 1)), 20.0 * 20.0 * 0.5 / (view.baseline_m * view.focal_px), 1e-12);     // along: z^2 sigma_d / (b f)
  EXPECT_NEAR(c(0, 1), 0.0, 1e-12);
}

}  // namespace
}  // namespace pgt::objects
