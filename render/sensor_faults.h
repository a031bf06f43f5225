#pragma once

// What a real camera pair does to the grey images a perfect one would deliver, applied after GL
// readback: lens vignetting, optical blur, the right camera's exposure/gain mismatch, and sensor
// noise (shot and read). Only StereoFrame::left and ::right change; the depth and id images are
// the truth behind the left pixels and stay exact. Every fault is off at its default, and with
// all of them off the images are untouched (the same bytes).
//
// The two faults that move the cameras rather than the pixels are rendered in the GL pose:
// CameraRig::right_rotation (a rectification error of the right camera) and RigPose::pitch_deg
// (the vehicle body's pitch, from sim/vehicle_pitch.h).

#include <cstdint>
#include <optional>
#include <vector>

#include "params/parameter_error.h"
#include "render/stereo_renderer.h"

namespace pgt::render {

struct ImageFaults {
  // Natural vignetting: the image is multiplied by 1 - s + s cos^4(theta), theta the angle of the
  // pixel's ray off the optical axis (tan theta = r / f, r the distance from the principal point
  // in px). s = 1 is the ideal thin lens' cos^4 law, 0 none. At 640x480, f = 600 px, the
  // corners get 1 - 0.52 s.
  double vignetting = 0;
  // Optical blur (defocus, diffraction, lens aberrations): a separable Gaussian of this sigma,
  // pixels, on both images; 0: none. Borders repeat the edge pixel.
  double blur_sigma_px = 0;
  // The right camera's exposure and gain mismatch: right = right_gain * right + right_offset_grey.
  double right_gain = 1;
  double right_offset_grey = 0;   // grey levels
  // Sensor noise, in grey levels, on both images, independent per pixel: read noise of
  // std read_noise_grey, and shot noise of a sensor with conversion gain shot_noise_e_per_grey
  // electrons per grey level: a pixel of signal I (grey) collects g I electrons, Poisson, so
  // its noise has variance I / g grey^2 (drawn as the Gaussian of that variance, accurate for
  // g I >> 1, i.e. everywhere but the darkest pixels). 0: no shot noise.
  double read_noise_grey = 0;
  double shot_noise_e_per_grey = 0;

  // True when any fault is on (the images change).
  bool any() const;
};

// The first field that is not finite or out of its range, keyed "ImageFaults.<field>"; nullopt
// when usable.
std::optional<params::ParameterError> validate(const ImageFaults& faults);

// Applies `faults` to frame.left and frame.right in place, in the order the light meets them:
// vignetting (lens), blur (optics), the right camera's gain and offset, then shot and read noise
// (sensor), rounding to the nearest grey level and clipping to [0, 255]. The noise comes from a
// generator seeded from `seed` alone (left image first, then right): the same frame, faults, rig
// and seed give the same bytes. Does nothing when !faults.any(). Throws std::invalid_argument for
// invalid faults (validate's text) or a frame whose size is not the rig's.
void apply_image_faults(const ImageFaults& faults, const CameraRig& rig, std::uint64_t seed, StereoFrame& frame);

// The blur of apply_image_faults on a float image (row-major, width x height): a separable Gaussian
// of sigma_px, cut at 4 sigma and normalised; borders repeat the edge pixel. sigma 0: unchanged.
void gaussian_blur(std::vector<float>& image, int width, int height, double sigma_px);

// The vignetting factor 1 - s + s cos^4(theta) of pixel (u, v) (pixel-centre coordinates).
double vignetting_factor(const CameraRig& rig, double strength, double u, double v);

}  // namespace pgt::render
