// The body's pitch (sim/vehicle_pitch.h) against the closed-form step response of a damped spring.
#include "sim/vehicle_pitch.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pgt::sim {
namespace {

// theta(t) from rest under a constant deceleration D: K D (1 - e^{-zeta w t} (cos w_d t +
// zeta / sqrt(1 - zeta^2) sin w_d t)), w_d = w sqrt(1 - zeta^2), for zeta < 1.
double step_response(const PitchDynamics& d, double deceleration, double t) {
  const double w = 2 * M_PI * d.natural_frequency_hz, z = d.damping_ratio, wd = w * std::sqrt(1 - z * z);
  return d.gain_deg_per_mps2 * deceleration *
         (1 - std::exp(-z * w * t) * (std::cos(wd * t) + z / std::sqrt(1 - z * z) * std::sin(wd * t)));
}

TEST(VehiclePitch, BrakingStepFollowsTheSpringDamperClosedForm) {
  const PitchDynamics d{0.3, 1.5, 0.4};
  PitchModel model(d);
  const double decel = 4.0, dt = 0.05;  // braking at 4 m/s^2, frames at 20 Hz
  double peak = 0;
  for (int k = 1; k <= 200; ++k) {
    const double pitch = model.step(-decel, dt);
    ASSERT_NEAR(pitch, step_response(d, decel, k * dt), 1e-6) << k;
    peak = std::max(peak, pitch);
  }
  EXPECT_NEAR(model.pitch_deg(), 0.3 * decel, 1e-6);  // steady state: gain x deceleration (nose down)
  // The sampled peak lies within one frame of the true one, 1.2 (1 + e^{-zeta pi / sqrt(1 - zeta^2)}).
  EXPECT_NEAR(peak, 1.2 * (1 + std::exp(-0.4 * M_PI / std::sqrt(1 - 0.16))), 0.01);
}

TEST(VehiclePitch, OvershootAtThePeakTimeMatchesTheDampingRatio) {
  for (const double zeta : {0.2, 0.5, 0.7}) {
    const PitchDynamics d{0.5, 1.2, zeta};
    PitchModel model(d);
    const double w = 2 * M_PI * d.natural_frequency_hz, peak_time = M_PI / (w * std::sqrt(1 - zeta * zeta));
    const double peak = model.step(-2.0, peak_time);  // one call: sub-steps inside
    const double steady = 0.5 * 2.0;
    EXPECT_NEAR(peak / steady - 1, std::exp(-zeta * M_PI / std::sqrt(1 - zeta * zeta)), 1e-6) << zeta;
  }
}

TEST(VehiclePitch, AcceleratingSquatsAndZeroGainStaysExactlyLevel) {
  PitchModel squat({0.2, 1.5, 0.6});
  for (int k = 0; k < 100; ++k) squat.step(3.0, 0.05);
  EXPECT_NEAR(squat.pitch_deg(), -0.6, 1e-4);  // nose up under acceleration
  PitchModel level(PitchDynamics{});
  for (int k = 0; k < 100; ++k) EXPECT_EQ(level.step(-8.0 + k, 0.05), 0.0);
}

TEST(VehiclePitch, RejectsInvalidDynamicsAndSteps) {
  EXPECT_FALSE(validate(PitchDynamics{}).has_value());
  auto key = [](const PitchDynamics& d) { return validate(d) ? validate(d)->key : std::string(); };
  EXPECT_EQ(key({-1, 1.5, 0.5}), "PitchDynamics.gain_deg_per_mps2");
  EXPECT_EQ(key({0.2, 0, 0.5}), "PitchDynamics.natural_frequency_hz");
  EXPECT_EQ(key({0.2, 1.5, 0}), "PitchDynamics.damping_ratio");
  EXPECT_EQ(key({0.2, INFINITY, 0.5}), "PitchDynamics.natural_frequency_hz");
  EXPECT_THROW(PitchModel(PitchDynamics{0.2, 1.5, -1}), std::invalid_argument);
  PitchModel model({0.2, 1.5, 0.5});
  EXPECT_THROW(model.step(1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(model.step(NAN, 0.05), std::invalid_argument);
}

}  // namespace
}  // namespace pgt::sim
