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

TEST(Odometry, SpeedScaleErrorAndYawRateBiasShowInTheMeans) {
  // 3 % scale error, 0.5 deg/s yaw-rate bias, with noise: the means over many frames.
  OdometryNoise noise;
  noise.speed_noise_mps = 0.2;
  noise.yaw_rate_noise_rps = 0.01;
  noise.yaw_rate_bias_rps = 0.5 * M_PI / 180;
  noise.speed_scale_error = 0.03;
  OdometryModel model(noise, 3);
  const int n = 20000;
  double speed = 0, yaw = 0;
  for (int i = 0; i < n; ++i) {
    const Odometry o = model.measure(12.0, 0.1);
    speed += o.speed_mps, yaw += o.yaw_rate_rps;
  }
  EXPECT_NEAR(speed / n, 12.0 * 1.03, 5 * 0.2 / std::sqrt(n));
  EXPECT_NEAR(yaw / n, 0.1 + 0.5 * M_PI / 180, 5 * 0.01 / std::sqrt(n));
  // Noise-free, the scale is exact and multiplies the truth only (not the bias).
  OdometryNoise scale_only;
  scale_only.speed_scale_error = -0.05;
  scale_only.speed_bias_mps = 0.1;
  EXPECT_DOUBLE_EQ(OdometryModel(scale_only, 1).measure(20, 0).speed_mps, 19.1);
  scale_only.speed_scale_error = -1;
  ASSERT_TRUE(validate(scale_only).has_value());
  EXPECT_EQ(validate(scale_only)->text(), "OdometryNoise.speed_scale_error: must be > -1");
}

TEST(Odometry, RejectsNegativeNoise) {
  ASSERT_TRUE(validate(OdometryNoise{-1, 0, 0, 0}).has_value());
  EXPECT_EQ(validate(OdometryNoise{-1, 0, 0, 0})->key, "OdometryNoise.speed_noise_mps");
  EXPECT_FALSE(validate(OdometryNoise{}).has_value());
  EXPECT_EQ(validate(OdometryNoise{0, 0, 0, NAN})->text(), "OdometryNoise.yaw_rate_bias_rps: must be finite");
}

}  // namespace
}  // namespace pgt::sim
