#include "sim/vehicle_pitch.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace pgt::sim {

std::optional<params::ParameterError> validate(const PitchDynamics& d) {
  const std::pair<const char*, double> fields[] = {{"gain_deg_per_mps2", d.gain_deg_per_mps2},
                                                   {"natural_frequency_hz", d.natural_frequency_hz},
                                                   {"damping_ratio", d.damping_ratio}};
  for (const auto& [name, v] : fields)
    if (!std::isfinite(v)) return params::ParameterError{std::string("PitchDynamics.") + name, "must be finite"};
  if (!(d.gain_deg_per_mps2 >= 0)) return params::ParameterError{"PitchDynamics.gain_deg_per_mps2", "must be >= 0"};
  if (!(d.natural_frequency_hz > 0)) return params::ParameterError{"PitchDynamics.natural_frequency_hz", "must be > 0"};
  if (!(d.damping_ratio > 0)) return params::ParameterError{"PitchDynamics.damping_ratio", "must be > 0"};
  return std::nullopt;
}

PitchModel::PitchModel(const PitchDynamics& dynamics) : dynamics_(dynamics) {
  if (auto error = validate(dynamics)) throw std::invalid_argument(error->text());
}

double PitchModel::step(double acceleration_mps2, double dt_s) {
  if (!(dt_s > 0) || !std::isfinite(dt_s)) throw std::invalid_argument("PitchModel::step: dt_s must be > 0");
  if (!std::isfinite(acceleration_mps2)) throw std::invalid_argument("PitchModel::step: the acceleration is not finite");
  if (dynamics_.gain_deg_per_mps2 == 0) return theta_deg_;  // level: exactly 0, whatever the acceleration
  const double omega = 2 * M_PI * dynamics_.natural_frequency_hz, zeta = dynamics_.damping_ratio;
  const double target = -dynamics_.gain_deg_per_mps2 * acceleration_mps2;  // the static pitch, deg
  // theta'' = omega^2 (target - theta) - 2 zeta omega theta'
  auto accel = [&](double theta, double rate) { return omega * omega * (target - theta) - 2 * zeta * omega * rate; };
  const double period = 1.0 / dynamics_.natural_frequency_hz;
  const int steps = std::max(1, static_cast<int>(std::ceil(dt_s / (period / 200.0))));
  const double h = dt_s / steps;
  double theta = theta_deg_, rate = rate_dps_;
  for (int i = 0; i < steps; ++i) {
    const double k1t = rate, k1r = accel(theta, rate);
    const double k2t = rate + 0.5 * h * k1r, k2r = accel(theta + 0.5 * h * k1t, rate + 0.5 * h * k1r);
    const double k3t = rate + 0.5 * h * k2r, k3r = accel(theta + 0.5 * h * k2t, rate + 0.5 * h * k2r);
    const double k4t = rate + h * k3r, k4r = accel(theta + h * k3t, rate + h * k3r);
    theta += h / 6 * (k1t + 2 * k2t + 2 * k3t + k4t);
    rate += h / 6 * (k1r + 2 * k2r + 2 * k3r + k4r);
  }
  theta_deg_ = theta;
  rate_dps_ = rate;
  return theta_deg_;
}

}  // namespace pgt::sim
