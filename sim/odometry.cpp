#include "sim/odometry.h"

#include <cmath>
#include <string>
#include <utility>

namespace pgt::sim {

std::optional<params::ParameterError> validate(const OdometryNoise& n) {
  const std::pair<const char*, double> fields[] = {{"speed_noise_mps", n.speed_noise_mps},
                                                   {"yaw_rate_noise_rps", n.yaw_rate_noise_rps},
                                                   {"speed_bias_mps", n.speed_bias_mps},
                                                   {"yaw_rate_bias_rps", n.yaw_rate_bias_rps},
                                                   {"speed_scale_error", n.speed_scale_error}};
  for (const auto& [name, v] : fields)
    if (!std::isfinite(v)) return params::ParameterError{std::string("OdometryNoise.") + name, "must be finite"};
  if (n.speed_noise_mps < 0) return params::ParameterError{"OdometryNoise.speed_noise_mps", "must be >= 0"};
  if (n.yaw_rate_noise_rps < 0) return params::ParameterError{"OdometryNoise.yaw_rate_noise_rps", "must be >= 0"};
  if (!(n.speed_scale_error > -1)) return params::ParameterError{"OdometryNoise.speed_scale_error", "must be > -1"};
  return std::nullopt;
}

OdometryModel::OdometryModel(const OdometryNoise& noise, std::uint64_t seed) : noise_(noise), generator_(seed) {}

Odometry OdometryModel::measure(double true_speed_mps, double true_yaw_rate_rps) {
  // Always draw both samples, so the noise sequence does not depend on which std is zero.
  const double n_speed = unit_normal_(generator_);
  const double n_yaw = unit_normal_(generator_);
  return {(1.0 + noise_.speed_scale_error) * true_speed_mps + noise_.speed_bias_mps + noise_.speed_noise_mps * n_speed,
          true_yaw_rate_rps + noise_.yaw_rate_bias_rps + noise_.yaw_rate_noise_rps * n_yaw};
}

}  // namespace pgt::sim
