#include "tracker/grid/ego_motion.h"

#include <gtest/gtest.h>

#include <cmath>

namespace pgt::grid {
namespace {

// Pose of an ego on a circle of radius R turning left, starting at the origin facing +z:
// position C + R (cos phi, sin phi) with C = (-R, 0), forward (-sin phi, cos phi).
struct CirclePose {
  double x, z, fx, fz;
};
CirclePose on_circle(double radius, double phi) {
  return {-radius + radius * std::cos(phi), radius * std::sin(phi), -std::sin(phi), std::cos(phi)};
}
// World point to the ego frame of a pose: x along the right vector (fz, -fx), z along forward.
void to_ego(const CirclePose& p, double wx, double wz, double& x, double& z) {
  const double dx = wx - p.x, dz = wz - p.z;
  x = dx * p.fz - dz * p.fx;
  z = dx * p.fx + dz * p.fz;
}

TEST(EgoMotion, StraightDriveShiftsPointsBack) {
  const RigidMotion2 m = ego_motion({10.0, 0.0, 0.1});
  double x, z;
  m.apply_point(2.0, 20.0, x, z);
  EXPECT_NEAR(x, 2.0, 1e-12);
  EXPECT_NEAR(z, 19.0, 1e-12);
}

TEST(EgoMotion, ExactOnACircleOverManySteps) {
  const double radius = 25.0, speed = 30.0 / 3.6, dt = 0.05, yaw_rate = speed / radius;
  const RigidMotion2 m = ego_motion({speed, yaw_rate, dt});
  // A static world point, seen from the ego, moved frame to frame by the compensation only.
  const double wx = -5.0, wz = 20.0;
  double x, z;
  to_ego(on_circle(radius, 0.0), wx, wz, x, z);
  for (int k = 1; k <= 60; ++k) {
    m.apply_point(x, z, x, z);
    double tx, tz;
    to_ego(on_circle(radius, yaw_rate * dt * k), wx, wz, tx, tz);
    ASSERT_NEAR(x, tx, 1e-9) << "frame " << k;
    ASSERT_NEAR(z, tz, 1e-9) << "frame " << k;
  }
}

TEST(EgoMotion, VelocitiesRotateWithTheFrame) {
  const RigidMotion2 m = ego_motion({5.0, 1.0, 0.1});  // turn left by 0.1 rad
  double vx, vz;
  m.apply_vector(0.0, 1.0, vx, vz);  // a world velocity straight ahead of the old frame
  EXPECT_NEAR(vx, std::sin(0.1), 1e-12);  // now slightly to the right
  EXPECT_NEAR(vz, std::cos(0.1), 1e-12);
}

}  // namespace
}  // namespace pgt::grid
