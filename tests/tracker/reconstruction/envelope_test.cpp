#include "tracker/reconstruction/envelope.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace pgt::recon {
namespace {

std::vector<Eigen::Vector2f> rectangle_outline(Eigen::Vector2f centre, float heading_deg, float length, float width) {
  const float a = heading_deg * 3.14159265f / 180.0f;
  const Eigen::Vector2f u(std::cos(a), std::sin(a)), w(-u.y(), u.x());
  std::vector<Eigen::Vector2f> pts;
  for (int i = -10; i <= 10; ++i) {
    const float s = static_cast<float>(i) / 20.0f;  // exact ends: the corners are shared
    pts.push_back(centre + s * length * u + 0.5f * width * w);
    pts.push_back(centre + s * length * u - 0.5f * width * w);
    pts.push_back(centre + 0.5f * length * u + s * width * w);
    pts.push_back(centre - 0.5f * length * u + s * width * w);
  }
  pts.push_back(centre);  // an interior point, far from every side
  return pts;
}

TEST(VisibleSidesRectangle, RecoversARotatedBox) {
  for (const float heading : {0.0f, 30.0f, 100.0f, 135.0f, 210.0f}) {
    const OrientedRectangle r = visible_sides_rectangle(rectangle_outline({2.0f, 10.0f}, heading, 4.0f, 1.8f));
    EXPECT_LT(std::fabs(r.orientation_deg - std::fmod(heading, 180.0f)), 0.3f) << heading;
    EXPECT_GE(r.orientation_deg, 0.0f);
    EXPECT_LT(r.orientation_deg, 180.0f);
    EXPECT_NEAR(r.length_m, 4.0f, 0.02f);
    EXPECT_NEAR(r.width_m, 1.8f, 0.03f);
    EXPECT_NEAR((r.centre_xz - Eigen::Vector2f(2.0f, 10.0f)).norm(), 0.0f, 1e-3f);
  }
}

TEST(VisibleSidesRectangle, FollowsAVisibleLShapeWhereMinimumAreaIsAmbiguous) {
  // Two faces only (stereo): the rear (1.8 m) and one side (4 m) of a box at 60°. Their
  // hull is a right triangle, whose hypotenuse rectangle has the same area as the box.
  const float a = 60.0f * 3.14159265f / 180.0f;
  const Eigen::Vector2f u(std::cos(a), std::sin(a)), w(-u.y(), u.x()), corner(1.0f, 8.0f);
  std::mt19937 rng(3);
  std::normal_distribution<float> noise(0.0f, 0.02f);
  std::vector<Eigen::Vector2f> pts;
  for (float s = 0.0f; s <= 4.0f; s += 0.05f) pts.push_back(corner + s * u + noise(rng) * w);
  for (float s = 0.0f; s <= 1.8f; s += 0.05f) pts.push_back(corner + s * w + noise(rng) * u);
  const OrientedRectangle r = visible_sides_rectangle(pts);
  EXPECT_LT(std::fabs(r.orientation_deg - 60.0f), 2.0f);
  EXPECT_NEAR(r.length_m, 4.0f, 0.1f);
  EXPECT_NEAR(r.width_m, 1.8f, 0.1f);
}

TEST(VisibleSidesRectangle, SingleFaceGivesItsDirection) {
  std::vector<Eigen::Vector2f> rear;
  for (float x = -0.9f; x <= 0.9f; x += 0.02f) rear.emplace_back(x, 15.0f);
  const OrientedRectangle r = visible_sides_rectangle(rear);
  EXPECT_LT(std::min(r.orientation_deg, 180.0f - r.orientation_deg), 0.3f);
  EXPECT_NEAR(r.length_m, 1.8f, 0.03f);
  EXPECT_NEAR(r.width_m, 0.0f, 0.01f);
  EXPECT_FLOAT_EQ(visible_sides_rectangle({}).length_m, 0.0f);
}

TEST(EnclosingRectangle, UsesTheGivenAxis) {
  const auto pts = rectangle_outline({0.0f, 5.0f}, 90.0f, 4.0f, 2.0f);
  const OrientedRectangle r = enclosing_rectangle(pts, 270.0f);
  EXPECT_FLOAT_EQ(r.orientation_deg, 270.0f);
  EXPECT_NEAR(r.length_m, 4.0f, 1e-3f);
  EXPECT_NEAR(r.width_m, 2.0f, 1e-3f);
  const OrientedRectangle across = enclosing_rectangle(pts, 0.0f);
  EXPECT_NEAR(across.length_m, 2.0f, 1e-3f);
}

}  // namespace
}  // namespace pgt::recon
