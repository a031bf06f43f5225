#pragma once
// Ego-motion compensation (paper section IV, eq. 3-7), as an exact rigid 2-D motion.
//
// Over dt the ego turns by psi = yaw_rate * dt (eq. 3, positive = counter-clockwise = left turn)
// and its origin travels the chord d = 2 v dt sin(psi/2) / psi (eq. 4) of the arc, at angle
// psi/2 from the old forward axis. The paper's eq. 5-6 write d cos(psi) and d sin(psi) for the x
// and z displacements, which with x to the right and z forward would move a car driving straight
// sideways; docs/architecture.md (frames) notes this. Here the chord direction is (-sin(psi/2), cos(psi/2))
// and a point p in the old frame is at R(-psi) (p - t) in the new one: a static point stays static.
#include <cmath>

namespace pgt::grid {

struct Odometry {
  double speed_mps = 0.0;     // of the grid origin, along its forward (z) axis
  double yaw_rate_rps = 0.0;  // positive counter-clockwise seen from above (left turn)
  double dt_s = 0.05;         // time since the previous frame
};

struct RigidMotion2 {
  double cos_psi = 1.0, sin_psi = 0.0;  // rotation R(-psi) coefficients
  double tx_m = 0.0, tz_m = 0.0;        // displacement of the origin, in the old frame

  // Old-frame position to new-frame position.
  void apply_point(double x, double z, double& x_new, double& z_new) const {
    const double dx = x - tx_m, dz = z - tz_m;
    x_new = cos_psi * dx + sin_psi * dz;
    z_new = -sin_psi * dx + cos_psi * dz;
  }
  // Old-frame vector (a ground velocity) to new-frame axes: rotation only.
  void apply_vector(double vx, double vz, double& vx_new, double& vz_new) const {
    vx_new = cos_psi * vx + sin_psi * vz;
    vz_new = -sin_psi * vx + cos_psi * vz;
  }
};

inline RigidMotion2 ego_motion(const Odometry& odo) {
  const double psi = odo.yaw_rate_rps * odo.dt_s;                       // eq. 3
  const double distance = std::abs(psi) < 1e-9
                              ? odo.speed_mps * odo.dt_s
                              : 2.0 * odo.speed_mps * odo.dt_s * std::sin(psi / 2.0) / psi;  // eq. 4
  RigidMotion2 m;
  m.cos_psi = std::cos(psi);
  m.sin_psi = std::sin(psi);
  m.tx_m = -distance * std::sin(psi / 2.0);
  m.tz_m = distance * std::cos(psi / 2.0);
  return m;
}

}  // namespace pgt::grid
