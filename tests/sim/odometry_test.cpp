#include "sim/odometry.h"

#include <gtest/gtest.h>

#include <cmath>

namespace pgt::sim {
namespace {

TEST(Odometry, NoiseFreeIsTruthPlusBias) {
  OdometryModel model({0, 0, 0.2, -0.01}, 7);
  const Odometry o = model.measure(10, 0.1);
  EXPECT_DOUBLE_EQ(o.speed_mps, 10.2);
  EXPECT_DOUBLE_EQ(o.yaw_rate_rps, 0.09);
}

TEST(Odometry, NoiseHasTheConfiguredStatisticsAndRepeatsWithTheSeed) {
  const OdometryNoise noise{0.5, 0.02, 0.1, 0.0};
  OdometryModel a(noise, 42), b(noise, 42), c(noise, 43);
  const int n = 20000;
  double sum = 0, sum2 = 0, yaw_sum2 = 0;
  bool differs_from_other_seed = false;
  for (int i = 0; i < n; ++i) {
    const Odometry oa = a.measure(5, 0), ob = b.measure(5, 0), oc = c.measure(5, 0);
    ASSERT_EQ(oa.speed_mps, ob.speed_mps);
    ASSERT_EQ(oa.yaw_rate_rps, ob.yaw_rate_rps);
    differs_from_other_seed |= oa.speed_mps != oc.speed_mps;
    sum += oa.speed_mps - 5;
    sum2 += (oa.speed_mps - 5.1) * (oa.speed_mps - 5.1);
    yaw_sum2 += oa.yaw_rate_rps * oa.yaw_rate_rps;
  }
  EXPECT_TRUE(differs_from_other_seed);
  EXPECT_NEAR(sum / n, 0.1, 0.02);                    // bias
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.5, 0.02);        // std
  EXPECT_NEAR(std::sqrt(yaw_sum2 / n), 0.02, 0.001);
}

TEST(Odometry, RejectsNegativeNoise) {
  EXPECT_FALSE((OdometryNoise{-1, 0, 0, 0}.validate().empty()));
  EXPECT_TRUE(OdometryNoise{}.validate().empty());
}

}  // namespace
}  // namespace pgt::sim
