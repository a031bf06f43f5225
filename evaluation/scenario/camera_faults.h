#pragma once
// The camera faults a scenario, --set, --params or a sweep can switch on: what a real stereo rig
// on a real car delivers beside the ideal images. Keys under camera.* (beside the stereo camera's
// own camera.* keys, which are what the tracker believes; these are what the tracker is not told),
// each declared once in camera_fault_parameters() with type, default, range, unit and doc. Every
// fault is off at its default, and then every output is the same as without this table.
//
// Where each one acts (the truth stays exact; only what the sensors deliver degrades):
// - image noise, blur, vignetting, the right camera's gain and offset: on the rendered left/right
//   grey images after readback (render/sensor_faults.h); depth and ids untouched;
// - the right camera's rotation (rectification error): in the rendered right camera's pose
//   (render::CameraRig::right_rotation);
// - the body's pitch from the ego's acceleration: in both rendered cameras' pose, one frame at a
//   time (sim/vehicle_pitch.h); the truth cells reproject the depth with the pitch it was
//   rendered with (StereoFrame::body_pitch_deg). The odometry faults are odometry.* keys.
#include "render/sensor_faults.h"
#include "render/stereo_renderer.h"
#include "sim/vehicle_pitch.h"
#include "params/parameter_table.h"

namespace pgt::eval {

struct CameraFaults {
  render::ImageFaults image;
  render::RightCameraRotation right_rotation;
  sim::PitchDynamics body_pitch;
};

const params::ParameterTable<CameraFaults>& camera_fault_parameters();

}  // namespace pgt::eval
