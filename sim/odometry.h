#pragma once
// Synthetic odometry: true rig speed and yaw rate with a scale error, constant bias and Gaussian
// noise, drawn from a generator seeded once, so a seeded run is repeatable:
//   speed = (1 + speed_scale_error) v + speed_bias + N(0, speed_noise^2),
//   yaw rate = omega + yaw_rate_bias + N(0, yaw_rate_noise^2).
#include <cstdint>
#include <optional>
#include <random>

#include "params/parameter_error.h"
#include "sim/sim_types.h"

namespace pgt::sim {

struct OdometryNoise {
  double speed_noise_mps = 0;      // std of the additive Gaussian noise
  double yaw_rate_noise_rps = 0;
  double speed_bias_mps = 0;       // constant offset
  double yaw_rate_bias_rps = 0;
  double speed_scale_error = 0;    // relative (0.02: the wheel odometry reads 2 % fast), > -1
};

// The first field that is not finite or out of its range (a negative std, a scale error <= -1),
// keyed "OdometryNoise.<field>"; nullopt when usable.
std::optional<params::ParameterError> validate(const OdometryNoise& noise);

class OdometryModel {
 public:
  OdometryModel(const OdometryNoise& noise, std::uint64_t seed);
  Odometry measure(double true_speed_mps, double true_yaw_rate_rps);
 private:
  OdometryNoise noise_;
  std::mt19937_64 generator_;
  std::normal_distribution<double> unit_normal_{0.0, 1.0};
};

}  // namespace pgt::sim
