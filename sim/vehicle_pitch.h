#pragma once
// The vehicle body's pitch under longitudinal acceleration, as a real car dives when it brakes and
// squats when it accelerates: a damped spring (the suspension) driven by the acceleration,
//
//   theta'' + 2 zeta omega theta' + omega^2 theta = -omega^2 K a(t),
//
// theta the pitch in degrees (> 0 nose down, the camera's pitch convention), a the ego's
// longitudinal acceleration (m/s^2, < 0 braking), K the static gain (degrees per m/s^2), omega =
// 2 pi natural_frequency_hz, zeta the damping ratio. Under a constant deceleration D from rest the
// pitch settles at K D; with zeta < 1 it first overshoots by exp(-zeta pi / sqrt(1 - zeta^2)) of
// that, at t = pi / (omega sqrt(1 - zeta^2)). Plain arithmetic: no libsumo.
#include <optional>

#include "params/parameter_error.h"

namespace pgt::sim {

struct PitchDynamics {
  double gain_deg_per_mps2 = 0;    // K: steady pitch per m/s^2 of deceleration; 0: the body stays level
  double natural_frequency_hz = 1.5;  // undamped pitch frequency of the suspension (cars: ~1-2 Hz)
  double damping_ratio = 0.5;      // zeta (cars: ~0.3-0.7)
};

// The first field that is not finite or out of its range, keyed "PitchDynamics.<field>"; nullopt
// when usable.
std::optional<params::ParameterError> validate(const PitchDynamics& dynamics);

class PitchModel {
 public:
  // Throws std::invalid_argument with validate's text for invalid dynamics. Starts level and at rest.
  explicit PitchModel(const PitchDynamics& dynamics);
  // Advances dt_s (> 0) under the acceleration held constant over the step (m/s^2); returns the
  // pitch at the step's end, degrees (> 0 nose down). Integrated by RK4 in sub-steps of at most
  // 1/200 of the natural period, so the result is the equation's to ~1e-9 of K a.
  double step(double acceleration_mps2, double dt_s);
  double pitch_deg() const { return theta_deg_; }

 private:
  PitchDynamics dynamics_;
  double theta_deg_ = 0, rate_dps_ = 0;
};

}  // namespace pgt::sim
