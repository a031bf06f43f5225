#pragma once
// A velocity known for a region of the grid by a layer above it (the object tracks' feedback,
// docs/tracks.md): an oriented box in the ego frame of the grid's last cycle, and a ground velocity
// in ego axes with its covariance.
namespace pgt::grid {

struct VelocityHint {
  double x_m = 0, z_m = 0;                     // the box's centre
  double axis_rad = 0;                         // its first axis, from +x towards +z
  double half_length_m = 0, half_width_m = 0;  // half extents along the first and second axis
  double vx_mps = 0, vz_mps = 0;
  double var_vx = 0, var_vz = 0, cov_vxvz = 0;  // (m/s)^2
};

}  // namespace pgt::grid
