#include "evaluation/scenario/camera_faults.h"

namespace pgt::eval {

const params::ParameterTable<CameraFaults>& camera_fault_parameters() {
  using C = CameraFaults;
  using I = render::ImageFaults;
  using R = render::RightCameraRotation;
  using P = sim::PitchDynamics;
  using params::number;
  static const params::ParameterTable<C> table({
      number("camera.read_noise_grey", &C::image, &I::read_noise_grey, "[0, 64]", "grey",
             "Gaussian read noise std on both images, grey levels (of 255)"),
      number("camera.shot_noise_e_per_grey", &C::image, &I::shot_noise_e_per_grey, "[0, 1000000]", "e-/grey",
             "shot noise: electrons per grey level g, noise variance I/g grey^2 at signal I; 0: none"),
      number("camera.blur_sigma_px", &C::image, &I::blur_sigma_px, "[0, 10]", "px",
             "Gaussian blur sigma on both images (optics); 0: none"),
      number("camera.vignetting", &C::image, &I::vignetting, "[0, 1]", "-",
             "lens falloff strength s: image times 1 - s + s cos^4(angle off axis); 1: the cos^4 law"),
      number("camera.right_gain", &C::image, &I::right_gain, "[0.25, 4]", "-",
             "right camera's exposure/gain mismatch: right = right_gain * right + right_offset_grey"),
      number("camera.right_offset_grey", &C::image, &I::right_offset_grey, "[-64, 64]", "grey",
             "right camera's black-level offset, grey levels"),
      number("camera.right_pitch_error_deg", &C::right_rotation, &R::pitch_deg, "[-5, 5]", "deg",
             "rectification error: right camera tilted down about its x axis; vertical disparity ~ -f tan(angle) rows"),
      number("camera.right_yaw_error_deg", &C::right_rotation, &R::yaw_deg, "[-5, 5]", "deg",
             "rectification error: right camera turned right about its y axis; disparities grow ~ f tan(angle) px"),
      number("camera.right_roll_error_deg", &C::right_rotation, &R::roll_deg, "[-5, 5]", "deg",
             "rectification error: right camera rolled about its optical axis; vertical disparity ~ -(u - cx) sin(angle)"),
      number("camera.body_pitch_gain_deg_per_mps2", &C::body_pitch, &P::gain_deg_per_mps2, "[0, 5]", "deg/(m/s^2)",
             "vehicle pitch: steady nose-down pitch per m/s^2 of deceleration (spring-damper); 0: none"),
      number("camera.body_pitch_frequency_hz", &C::body_pitch, &P::natural_frequency_hz, "(0, 10]", "Hz",
             "vehicle pitch: natural frequency of the suspension's pitch mode"),
      number("camera.body_pitch_damping_ratio", &C::body_pitch, &P::damping_ratio, "(0, 4]", "-",
             "vehicle pitch: damping ratio zeta (< 1 overshoots by exp(-zeta pi / sqrt(1 - zeta^2)))"),
  });
  return table;
}

}  // namespace pgt::eval
