#pragma once
// The analytic worlds the tests share, each rendered once per test binary.
#include "tests/tracker/stereo/analytic_world.h"

namespace pgt::stereo::testing {

// The scenario's default rig (640x480, f 600 px, b 0.30 m, 1.3 m high, level).
inline StereoCamera default_camera() { return StereoCamera{}; }

// A street: boxes with faces on cell centres (x, z = k·0.1 + 0.05 m) so exact answers do not
// sit on cell edges. Box 4 is 0.15 m tall (below min_obstacle_height_m) and box 5 floats at
// 3.3–4.0 m (above max_obstacle_height_m): neither may become an obstacle.
inline World street_world() {
  World w;
  w.boxes = {
      {{-1.05, 0.0, 10.05}, {1.05, 1.6, 12.05}},   // car ahead, 10 m
      {{2.05, 0.0, 17.05}, {3.55, 1.8, 19.05}},    // car right, 17 m
      {{-2.05, 0.0, 6.05}, {-1.55, 1.2, 6.55}},    // pedestrian-sized, left, 6 m
      {{-5.05, 0.0, 28.05}, {-3.55, 1.5, 30.05}},  // far car, 28 m, left of the near one
      {{3.05, 0.0, 8.05}, {4.05, 0.15, 9.05}},     // kerb-like slab, too low
      {{-4.05, 3.3, 13.05}, {-2.55, 4.0, 14.05}},  // overhanging sign, too high
  };
  return w;
}

inline const RenderedPair& flat_road_frame() {
  static const RenderedPair frame = render(World{}, default_camera());
  return frame;
}

inline const RenderedPair& street_frame() {
  static const RenderedPair frame = render(street_world(), default_camera());
  return frame;
}

// The true rig of the pitched frame: 1.42 m high, 1.5° down; the nominal rig says 1.3 m, level.
inline StereoCamera pitched_true_camera() {
  StereoCamera c;
  c.height_m = 1.42;
  c.pitch_deg = 1.5;
  return c;
}

inline const RenderedPair& pitched_frame() {
  static const RenderedPair frame = [] {
    World w;
    w.boxes = {{{-1.05, 0.0, 12.05}, {1.05, 1.6, 14.05}}};
    return render(w, pitched_true_camera());
  }();
  return frame;
}

}  // namespace pgt::stereo::testing
